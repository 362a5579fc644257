# Integration tests: the real craterd and crater binaries driven by pytest
# (client/python is the client). One ctest entry per test file.
if(TARGET craterd AND TARGET crater)
  set(CRATER_PYTHON /usr/bin/python3)
  file(GLOB CRATER_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(test_file IN LISTS CRATER_INTEGRATION_TESTS)
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME integration.${test_name}
      COMMAND ${CRATER_PYTHON} -m pytest -q ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(integration.${test_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/client/python;CRATER_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
      LABELS integration
      TIMEOUT 900)
  endforeach()
endif()
