# Fuzz harnesses (issue 12): the libFuzzer binaries fuzz_<name> when
# CRATER_FUZZ is on (clang; `make fuzz` builds them in build-fuzz), and in
# every build fuzz.<name>_replay, which feeds the seed corpus and every input
# that once crashed the harness (regressions/<name>/) through it once.
add_library(crater_fuzz_result_reader STATIC result_reader.cpp)
target_compile_options(crater_fuzz_result_reader PRIVATE ${CRATER_WARNINGS})
target_link_libraries(crater_fuzz_result_reader PUBLIC hdf5::hdf5)

# crater_fuzz_harness(<name> LIBRARIES <targets>...)
function(crater_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  if(CRATER_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE ${CRATER_WARNINGS})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBRARIES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
  target_compile_options(fuzz_${name}_replay PRIVATE ${CRATER_WARNINGS})
  target_link_libraries(fuzz_${name}_replay PRIVATE ${ARG_LIBRARIES})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME fuzz.${name}_replay COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz.${name}_replay PROPERTIES LABELS fuzz)
endfunction()

crater_fuzz_harness(spec LIBRARIES crater_scene)
crater_fuzz_harness(result LIBRARIES crater_fuzz_result_reader crater_scene)
crater_fuzz_harness(study LIBRARIES crater_study)

# The loader reads the seed results completely and refuses what is not one.
add_executable(crater_fuzz_reader_tests test_result_reader.cpp)
target_compile_options(crater_fuzz_reader_tests PRIVATE ${CRATER_WARNINGS})
target_compile_definitions(crater_fuzz_reader_tests PRIVATE
  CRATER_RESULT_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus/result"
  CRATER_FUZZ_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
target_link_libraries(crater_fuzz_reader_tests PRIVATE crater_fuzz_result_reader GTest::gtest_main)
add_test(NAME fuzz.result_reader COMMAND crater_fuzz_reader_tests)
set_tests_properties(fuzz.result_reader PROPERTIES LABELS fuzz)
