# The Python module lt3b, built into build/python/lt3b (PYTHONPATH=build/python), and its pytest
# suite as one ctest test. Missing Debian packages (scripts/bootstrap installs them) stop the
# configuration here rather than skipping the suite in silence.

# The Debian packages bootstrap installs (numpy, pytest, scipy, ...) belong to the system
# interpreter; a python3 earlier in PATH (pyenv, conda) has its own site-packages without them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# numpy at run time; the test suite's packages only when the tests are built.
set(needed numpy)
if(LT3B_BUILD_TESTS)
  string(APPEND needed ", scipy, pytest, matplotlib, erfa")
endif()
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c "import ${needed}"
  RESULT_VARIABLE missing_python_packages
  ERROR_VARIABLE missing_python_error)
if(missing_python_packages)
  message(FATAL_ERROR
    "${Python3_EXECUTABLE} cannot import ${needed} (${missing_python_error}): run "
    "scripts/bootstrap, or configure with -DLT3B_BUILD_PYTHON=OFF")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(LT3B_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# NO_EXTRAS: no LTO, which the static stage libraries do not have and which doubles the link.
pybind11_add_module(lt3b_python MODULE NO_EXTRAS
                    src/module.cc src/common.cc src/cr3bp.cc src/halo.cc src/approx.cc src/indirect.cc
                    src/shooting.cc src/validation.cc src/export.cc src/ladder.cc)
set_target_properties(lt3b_python PROPERTIES
  OUTPUT_NAME _lt3b
  LIBRARY_OUTPUT_DIRECTORY ${LT3B_PYTHON_DIR}/lt3b)
target_link_libraries(lt3b_python PRIVATE lt3b_all lt3b_warnings)
# The package's pure-Python files beside the extension, so that the build tree is importable.
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(lt3b/${file} ${LT3B_PYTHON_DIR}/lt3b/${file} COPYONLY)
endforeach()

if(LT3B_BUILD_TESTS)
  # --basetemp in this build: pytest's default, /tmp/pytest-of-<user>, is shared with every other
  # build tree's run and pruned by each of them.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_tmp ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(python_environment
      "PYTHONPATH=${LT3B_PYTHON_DIR};LT3B_SOURCE_DIR=${PROJECT_SOURCE_DIR};LT3B_EXE=$<TARGET_FILE:lt3b>")
  if(LT3B_SANITIZE)
    # The interpreter is not instrumented: the sanitizers' runtimes must be loaded before the
    # module, and the leak check is off because CPython keeps its own allocations at exit (the
    # C++ tests check our code for leaks).
    foreach(runtime libasan.so libubsan.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
                      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND preload ${path})
    endforeach()
    list(JOIN preload ":" preload)
    list(APPEND python_environment "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "${python_environment}" LABELS slow TIMEOUT ${slow_timeout})
endif()
