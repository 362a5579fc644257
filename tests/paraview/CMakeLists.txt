# ParaView, for real (issue 10 item 7): a result's XDMF through ParaView's own
# reader, a PNG of damage on a cut through the shot line, checked.
if(TARGET crater)
  add_test(NAME paraview.render_damage
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_render.py --crater $<TARGET_FILE:crater>)
  set_tests_properties(paraview.render_damage PROPERTIES
    ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE"
    LABELS paraview
    TIMEOUT 900)
endif()
