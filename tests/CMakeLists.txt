# One test executable per unit: tests/<unit>_test.cc, linked against every stage library.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(NOT LT3B_WITH_PAGMO)
  list(FILTER test_sources EXCLUDE REGEX "/pagmo_optimizer_test\\.cc$")
endif()
include(GoogleTest)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lt3b_all lt3b_warnings GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE LT3B_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LT3B_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  if(name STREQUAL "cli_test" OR name STREQUAL "verify_test" OR name STREQUAL "halo_command_test"
     OR name STREQUAL "fuel_cli_test" OR name STREQUAL "sweep_cli_test")
    add_dependencies(${name} lt3b)  # runs the executable
  endif()
endforeach()

# A real single-node Slurm cluster on localhost (tests/sweep_slurm_test.sh): needs root and the
# packages scripts/bootstrap installs; it fails, never skips, without them.
add_test(NAME sweep_slurm_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh $<TARGET_FILE:lt3b> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_slurm_test PROPERTIES LABELS slurm TIMEOUT 300)

# The READMEs quote committed results' tables (scripts/splice_docs): the quotes equal the files.
add_test(NAME readme_quotes_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/splice_docs --check README.md
                 shooting/README.md)
