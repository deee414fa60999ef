cmake_minimum_required(VERSION 3.25)
project(lt3b VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LT3B_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LT3B_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(LT3B_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LT3B_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(LT3B_BUILD_PYTHON "Build the pybind11 module lt3b into build/python and its pytest suite" ON)
option(LT3B_WITH_PAGMO "Build pagmo2's optimisers for lt3b approx --optimizer (needs libpagmo-dev)" OFF)
if(LT3B_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LT3B_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
if(LT3B_WITH_PAGMO)
  find_package(Pagmo 2.18 REQUIRED)
endif()

# Warnings apply to our targets only; third-party headers come in as SYSTEM through imported targets.
add_library(lt3b_warnings INTERFACE)
target_compile_options(lt3b_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(LT3B_SANITIZE)
  # UBSan stops at its first finding, so that a test fails instead of printing and passing.
  target_compile_options(lt3b_warnings INTERFACE -fsanitize=address,undefined
                                                 -fno-sanitize-recover=undefined
                                                 -fno-omit-frame-pointer)
  target_link_options(lt3b_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(LT3B_FUZZ)
  # Coverage for the fuzzer in every library it reaches; the targets link libFuzzer's main.
  target_compile_options(lt3b_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-omit-frame-pointer)
  target_link_options(lt3b_warnings INTERFACE -fsanitize=address,undefined)
endif()

# The Python module links the stage libraries into a shared object, so their code must be
# position-independent; the cost on x86-64 is within the benchmarks' noise.
if(LT3B_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(cr3bp)
add_subdirectory(approx)
add_subdirectory(indirect)
add_subdirectory(shooting)
add_subdirectory(validation)
add_subdirectory(sweep)

# Everything the executable, the tests and the benchmarks link against.
add_library(lt3b_all INTERFACE)
target_link_libraries(lt3b_all INTERFACE lt3b_cr3bp lt3b_approx lt3b_indirect lt3b_shooting
                                          lt3b_validation lt3b_sweep)

add_subdirectory(app)

if(LT3B_BUILD_TESTS)
  enable_testing()
endif()
if(LT3B_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LT3B_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_dependencies(robustness_test lt3b)  # runs `lt3b verify`
endif()
if(LT3B_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(LT3B_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
