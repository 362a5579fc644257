# `make paper QUICK=1` in make test (issue 13): the paper's figures regenerated
# on a coarse mesh through a local daemon, then checked for every figure and table.
if(TARGET craterd AND TARGET crater)
  add_test(NAME paper.quick
    COMMAND /bin/sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/paper-quick' '${CMAKE_CURRENT_BINARY_DIR}/paper-quick-work' && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/make_paper.py' --quick --out '${CMAKE_CURRENT_BINARY_DIR}/paper-quick' --work '${CMAKE_CURRENT_BINARY_DIR}/paper-quick-work' && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/check_paper.py' '${CMAKE_CURRENT_BINARY_DIR}/paper-quick'")
  set_tests_properties(paper.quick PROPERTIES
    ENVIRONMENT "CRATER_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};OMP_WAIT_POLICY=PASSIVE"
    TIMEOUT 1200)
endif()
