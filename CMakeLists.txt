cmake_minimum_required(VERSION 3.25)
project(gr1x VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GR1X_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GR1X_TSAN "Build with ThreadSanitizer (the threaded tests: .ci/run, docs/testing.md)" OFF)
option(GR1X_NATIVE "Optimise for the building machine (-march=native)" ON)
option(GR1X_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; ASan + UBSan)" OFF)
option(GR1X_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GR1X_BUILD_BENCH "Build the Google Benchmark suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports -Wrestrict false positives inside std::string concatenation
# (GCC bug 105651); the code it points at is the standard library's.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(GR1X_NATIVE)
    add_compile_options(-march=native)
    # AMD's Zen 1 and Zen 2 (family 0x17; Hygon's Dhyana, 0x18, is Zen 1)
    # have BMI2 but run pext in microcode, some 250 cycles instead of 3, so
    # the loops that gather bits with it (lift_states, support_slot, the
    # fixpoint's byte packing) are faster in their portable form there.
    if(EXISTS /proc/cpuinfo)
      file(READ /proc/cpuinfo GR1X_CPUINFO LIMIT 2048)
      if(GR1X_CPUINFO MATCHES "(AuthenticAMD|HygonGenuine)" AND GR1X_CPUINFO MATCHES "cpu family[ \t]*: (23|24)\n")
        add_compile_options(-mno-bmi2)
        message(STATUS "gr1x: AMD CPU family ${CMAKE_MATCH_1} (Zen 1/2, pext in microcode): building with -mno-bmi2")
      endif()
    endif()
  endif()
endif()
if(GR1X_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GR1X_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GR1X_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation everywhere; the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GR1X_TSAN)
  if(GR1X_SANITIZE OR GR1X_FUZZ)
    message(FATAL_ERROR "GR1X_TSAN cannot be combined with GR1X_SANITIZE or GR1X_FUZZ (ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# SuiteSparse:GraphBLAS (Debian: libgraphblas-dev), for the `graphblas` engine.
find_path(GRAPHBLAS_INCLUDE_DIR GraphBLAS.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(GRAPHBLAS_LIBRARY NAMES graphblas REQUIRED)
add_library(GraphBLAS::GraphBLAS UNKNOWN IMPORTED)
set_target_properties(GraphBLAS::GraphBLAS PROPERTIES IMPORTED_LOCATION ${GRAPHBLAS_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${GRAPHBLAS_INCLUDE_DIR})

add_subdirectory(ir)
add_subdirectory(solver)
add_subdirectory(frontend)
add_subdirectory(exec)

if(GR1X_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GR1X_FUZZ)
  add_subdirectory(tests/fuzz ${PROJECT_BINARY_DIR}/fuzz-harnesses)
endif()
if(GR1X_BUILD_TESTS OR GR1X_BUILD_BENCH)
  # The instance families and their generators (the tests use them too); the
  # Google Benchmark suite itself only with GR1X_BUILD_BENCH.
  add_subdirectory(bench)
endif()
