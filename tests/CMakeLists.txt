include(GoogleTest)

# Unit and verification tests of the core: one executable, every test in ctest.
file(GLOB_RECURSE CRATER_CORE_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
add_executable(crater_core_tests ${CRATER_CORE_TESTS})
target_include_directories(crater_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crater_core_tests PRIVATE crater_core GTest::gtest_main hdf5::hdf5)
# One OpenMP thread per test: ctest runs tests side by side, and spinning
# OpenMP threads on shared cores slow everything down many times over.
gtest_discover_tests(crater_core_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
add_subdirectory(benchmark)

# DESIGN §1.1: no core/ folder includes one of its own or a higher rank.
add_test(NAME layering.core_includes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py ${PROJECT_SOURCE_DIR}/core)

# The top-level Makefile's recipes are valid shell for each README command
# (make -n prints them, sh -n parses without running): `make bench` without
# BENCH_JSON was a syntax error that no test saw.
add_test(NAME makefile.recipes_parse
  COMMAND bash -c "for target in build demo test bench 'bench BENCH_JSON=bench.json' paper sanitize fuzz; do make -s -n -C ${PROJECT_SOURCE_DIR} BUILD_DIR=${CMAKE_BINARY_DIR} $target | sh -n || { echo \"make $target: recipe does not parse\"; exit 1; }; done")

# Fuzz harnesses and their replay of the seed corpus and past crashes (issue 12).
add_subdirectory(fuzz)

# The randomized stress sweep (issue 12): 20 seeded scenes in make test.
add_subdirectory(stress)

# The paper's figures on a coarse mesh (issue 13).
add_subdirectory(paper)

# A result opened and rendered by ParaView (issue 10).
add_subdirectory(paraview)
