cmake_minimum_required(VERSION 3.25)
project(crater VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(SQLite3 REQUIRED)

# Sanitizer builds (`make sanitize`, `make fuzz`): every target, generated code
# included, is built with the listed sanitizers, e.g. -DCRATER_SANITIZE=address,undefined
# or =thread. An error is fatal (no recovery), so a UBSan report fails its test.
set(CRATER_SANITIZE "" CACHE STRING "Sanitizers to build with (address,undefined | thread); empty for none")
# libFuzzer harnesses (tests/fuzz): needs clang; instruments every target for coverage.
option(CRATER_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(CRATER_SANITIZE)
  add_compile_options(-fsanitize=${CRATER_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CRATER_SANITIZE})
endif()
if(CRATER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CRATER_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The build machine's vector unit where it has one, since a build here runs
# on the machine that built it: x86-64-v3 (AVX2, FMA) took 11-14% off the
# one-thread element grind, and gives the batched element kernels 4
# elements per register (base/lanes.hpp). Multiply-adds are not fused
# (-ffp-contract=off, also ISO C++'s default), so the answers stay bitwise
# those of a baseline x86-64 build. -DCRATER_X86_64_V3=OFF for a portable build.
# x86-64-v4 (AVX-512, 8 elements per register: bench_grind J2 0.253 -> 0.217 us
# and the restructure guard identical) is opt-in, -DCRATER_X86_64_V4=ON: with
# g++ 12.2 at -O3 the HJC update of
# HjcDamageStrength.VirginTensionThroughUpdateErodesAtMinusT leaves a shear
# stress of 0.93 MPa after an isotropic strain increment (the v3 build: none).
# Not traced yet (a compiler fault, or undefined behaviour v3 hides), so v4
# is not safe to default to.
option(CRATER_X86_64_V3 "Build for x86-64-v3 (AVX2, FMA) when the build machine has it" ON)
option(CRATER_X86_64_V4 "Build for x86-64-v4 (AVX-512) when the build machine has it (needs CRATER_X86_64_V3)" OFF)
if(CRATER_X86_64_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") &&
    __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi\") && __builtin_cpu_supports(\"bmi2\") ? 0 : 1; }"
    CRATER_BUILD_MACHINE_HAS_X86_64_V3)
  if(CRATER_X86_64_V4)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v4")
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx512f\") &&
      __builtin_cpu_supports(\"avx512bw\") && __builtin_cpu_supports(\"avx512cd\") &&
      __builtin_cpu_supports(\"avx512dq\") && __builtin_cpu_supports(\"avx512vl\") ? 0 : 1; }"
      CRATER_BUILD_MACHINE_HAS_X86_64_V4)
  endif()
  unset(CMAKE_REQUIRED_FLAGS)
  if(CRATER_X86_64_V4 AND CRATER_BUILD_MACHINE_HAS_X86_64_V4 AND CRATER_BUILD_MACHINE_HAS_X86_64_V3)
    add_compile_options(-march=x86-64-v4 -ffp-contract=off)
  elseif(CRATER_BUILD_MACHINE_HAS_X86_64_V3)
    add_compile_options(-march=x86-64-v3 -ffp-contract=off)
  endif()
endif()

# Warnings for our own code only (generated code is compiled without them).
set(CRATER_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

add_subdirectory(proto)

add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(client)

enable_testing()
add_subdirectory(tests)
