# Benchmark programs: built with everything, run by hand (`make bench`), never timed in tests.
file(GLOB CRATER_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${CRATER_BENCHMARKS})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE crater_core)
endforeach()

# The independent resistance reference of issue 14 (dynamic spherical cavity
# expansion in Table 1 concrete): its self-checks against closed forms run
# with the tests; the table and the plot come from running it by hand.
add_test(NAME verification.cavity_expansion_reference
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cavity_expansion.py --no-plot)

# The Forrestal (1994) band of DESIGN §8.1: the four crater-region readings
# reproduce the ranges DESIGN quotes, the band is 0.9x lowest to 1.1x highest,
# and each reading is continuous where the projectile starts to stop in the crater.
add_test(NAME verification.forrestal_band
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_forrestal.py)

# work_precision.py's Richardson extrapolation recovers exact power laws and
# refuses to extrapolate outside the asymptotic range.
add_test(NAME verification.work_precision_extrapolation
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_work_precision.py)
