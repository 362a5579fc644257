# 20 scenes of the seeded stress sweep: each must complete or fail with a
# named diagnostic, with no crash and no NaN or Inf in its result. The wall
# limit only turns a hang into a reported outcome; 200 scenes are the
# benchmark (tests/stress/README.md).
if(TARGET crater)
  add_test(NAME stress.sweep_20
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stress_sweep.py --count 20 --seed 12 --wall-limit 60)
  set_tests_properties(stress.sweep_20 PROPERTIES
    ENVIRONMENT "CRATER_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};OMP_WAIT_POLICY=PASSIVE"
    LABELS stress
    TIMEOUT 3600)
endif()
