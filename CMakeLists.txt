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
# ON in CI (.ci/run): a new warning fails the build there, while a newer compiler's new warnings do
# not stop a user's build.
option(LT3B_WERROR "Treat compiler warnings in lt3b's own targets as errors" OFF)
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
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(ERFA REQUIRED)  # cmake/FindERFA.cmake
if(LT3B_WITH_PAGMO)
  find_package(Pagmo 2.18 REQUIRED)
endif()

# Warnings apply to our targets only; third-party headers come in as SYSTEM through imported targets.
add_library(lt3b_warnings INTERFACE)
target_compile_options(lt3b_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(LT3B_WERROR)
  target_compile_options(lt3b_warnings INTERFACE -Werror)
endif()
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

include(GNUInstallDirs)
# The stage library lt3b_<stage> (lt3b::<stage>) of the folder <stage>/ from the given sources. Its
# headers are included as "<stage>/x.h" from the source root in the build and from include/ once
# installed; the warnings are the build's own and stay out of the exported interface.
function(lt3b_add_stage stage)
  add_library(lt3b_${stage} STATIC ${ARGN})
  add_library(lt3b::${stage} ALIAS lt3b_${stage})
  target_include_directories(lt3b_${stage} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(lt3b_${stage} PRIVATE $<BUILD_INTERFACE:lt3b_warnings>)
  set_target_properties(lt3b_${stage} PROPERTIES EXPORT_NAME ${stage})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${stage}
          FILES_MATCHING PATTERN "*.h")
  set_property(GLOBAL APPEND PROPERTY LT3B_STAGES lt3b_${stage})
endfunction()

add_subdirectory(cr3bp)
add_subdirectory(approx)
add_subdirectory(indirect)
add_subdirectory(ephemeris)
add_subdirectory(shooting)
add_subdirectory(validation)
add_subdirectory(sweep)

# Everything the executable, the tests and the benchmarks link against (lt3b::all when installed).
add_library(lt3b_all INTERFACE)
target_link_libraries(lt3b_all INTERFACE lt3b_cr3bp lt3b_approx lt3b_indirect lt3b_shooting
                                          lt3b_ephemeris lt3b_validation lt3b_sweep)
set_target_properties(lt3b_all PROPERTIES EXPORT_NAME all)

add_subdirectory(app)

# The package lt3b for find_package (tests/consumer is its user): the stage libraries as
# lt3b::<stage> and lt3b::all, their headers under include/<stage>/ so that "cr3bp/case.h" reads the
# same inside and outside the tree, and the lt3b executable as lt3b::lt3b.
get_property(lt3b_stages GLOBAL PROPERTY LT3B_STAGES)
set_target_properties(lt3b PROPERTIES EXPORT_NAME lt3b)
install(TARGETS ${lt3b_stages} lt3b_all lt3b EXPORT lt3bTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(lt3b_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/lt3b)
install(EXPORT lt3bTargets NAMESPACE lt3b:: DESTINATION ${lt3b_cmake_dir})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lt3bConfig.cmake.in ${PROJECT_BINARY_DIR}/lt3bConfig.cmake
                              INSTALL_DESTINATION ${lt3b_cmake_dir})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lt3bConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lt3bConfig.cmake ${PROJECT_BINARY_DIR}/lt3bConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindERFA.cmake
        DESTINATION ${lt3b_cmake_dir})

if(LT3B_BUILD_TESTS)
  enable_testing()
  # Every test is labelled fast or slow: slow ones take more than ~5 s in a Release build on the CI
  # machine (2 cores, ctest -j2; build/Testing/Temporary/CTestCostData.txt has the last run's
  # times), so that `ctest -L fast` is the quick check. The timeouts stop a hang with room for a
  # loaded machine; the sanitizers' build runs several times slower (scripts/sanitize).
  if(LT3B_SANITIZE)
    set(timeout_scale 8)
  else()
    set(timeout_scale 1)
  endif()
  math(EXPR fast_timeout "60 * ${timeout_scale}")
  math(EXPR slow_timeout "600 * ${timeout_scale}")
endif()
if(LT3B_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LT3B_BUILD_TESTS)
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
