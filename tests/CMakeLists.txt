# One test executable per unit: tests/<unit>_test.cc, linked against every stage library.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(NOT LT3B_WITH_PAGMO)
  list(FILTER test_sources EXCLUDE REGEX "/pagmo_optimizer_test\\.cc$")
endif()

# The slow tests of each executable, slow_<executable>. Measured 2026-12-18 on the shared 2-core
# machine (load ~9), each run alone: 5 to 14 s (approx_solver_test's 33 s at -j2); every fast one
# under 4 s alone, most under 0.2 s.
set(slow_altitude_bound_test AltitudeContinuationTest.AddsATouchOnTheWayAndStallsWithoutTheChange)
set(slow_approx_solver_test ApproxSolverTest.ScreeningAndPolishAreDeterministicAcrossThreadCounts)
set(slow_ladder_cli_test LadderCliTest.TenToNineNewtonsIsReadBackAndResumed)  # ~12 s alone
set(slow_fuel_shooting_test FuelShootingTest.ASweepStepStaysInTheFamily)  # ~19 s alone
set(slow_fuel_run_test FuelRunTest.ItReachesTheCommittedTransferAndReportsEveryStep)  # ~9 s
set(slow_scan_resume_cli_test ScanResumeCliTest.ARerunReadsTheRowsBack)  # ~15 s alone
set(slow_revolution_continuation_test
    RevolutionContinuationTest.FillsBothNeighboursOfTheTenNewtonExtremal)
set(slow_shoot_pipeline_test ShootPipelineTest.AnInterruptSkipsTheStagesAfterIt)
set(slow_thrust_continuation_test ThrustWalkTest.AFamilyThatEndsHandsOverToTheNextCountByRotation)  # ~60 s
set(slow_sweep_cli_test SweepCliTest.ScanPlanIsCollectedFromItsScanJson)

include(GoogleTest)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/x.h"
  target_link_libraries(${name} PRIVATE lt3b_all lt3b_warnings GTest::gtest_main GTest::gmock)
  # The command-line tests run the lt3b this build made, wherever it is.
  target_compile_definitions(${name} PRIVATE LT3B_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LT3B_EXE="$<TARGET_FILE:lt3b>")
  add_dependencies(${name} lt3b)
  # testing::TempDir(): one directory per executable in this build, so that neither another build
  # tree's run nor another executable's test can write the same file; within an executable the
  # names are the test's own (ctest -j runs its tests side by side).
  set(tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp/${name}/)
  file(MAKE_DIRECTORY ${tmp})
  set(slow "${slow_${name}}")
  if(slow)
    list(JOIN slow ":" slow)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER ${slow}
                         PROPERTIES LABELS slow TIMEOUT ${slow_timeout} ENVIRONMENT TEST_TMPDIR=${tmp})
    set(fast "-${slow}")
  else()
    set(fast "*")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER ${fast}
                       PROPERTIES LABELS fast TIMEOUT ${fast_timeout} ENVIRONMENT TEST_TMPDIR=${tmp})
endforeach()
target_link_libraries(dpso_test PRIVATE OpenMP::OpenMP_CXX)  # sets the OpenMP default itself

# A real single-node Slurm cluster on localhost (tests/sweep_slurm_test.sh): needs root and the
# packages scripts/bootstrap installs; it fails, never skips, without them.
add_test(NAME sweep_slurm_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh $<TARGET_FILE:lt3b> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_slurm_test PROPERTIES LABELS "slurm;slow" TIMEOUT ${slow_timeout})

# The installed package used from outside the tree (tests/consumer/), built with this build's
# compiler (and its sanitizers' runtime, which the installed libraries need).
set(consumer_args -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND consumer_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
if(LT3B_SANITIZE)
  list(APPEND consumer_args -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
add_test(NAME consumer_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${consumer_args})
set_tests_properties(consumer_test PROPERTIES LABELS slow TIMEOUT ${slow_timeout})

# scripts/sanitize --quick, the sanitizers' CI leg: executables that between them reach every
# stage library, each file reader and, through cli_test, every subcommand of lt3b. One target, so
# that make builds them side by side (the targets of one `cmake --build --target` run in turn).
add_custom_target(sanitize_quick)
add_dependencies(sanitize_quick
                 lt3b
                 shoot_pipeline_test
                 approx_solver_test
                 polish_test
                 approx_free_phase_test
                 free_phase_test
                 fuel_shooting_test
                 halo_test
                 integrator_test
                 solution_io_test
                 bad_input_test
                 report_io_test
                 compare_test
                 scan_test
                 sweep_plan_test
                 oem_export_test
                 cli_test)

# Every tracked .h and .cc as clang-format writes it (scripts/check_format; scripts/format fixes).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format)
set_tests_properties(format_check PROPERTIES LABELS fast TIMEOUT ${fast_timeout})

# The README and the docs quote committed results' tables (scripts/docs): the quotes equal the
# files.
add_test(NAME readme_quotes_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/docs --check README.md docs/results.md
                 docs/guide.md docs/formats.md docs/design.md shooting/README.md
                 docs/ladder/README.md)
set_tests_properties(readme_quotes_test PROPERTIES LABELS fast TIMEOUT ${fast_timeout})

# The committed approximate solutions, fixed point and free phase, re-integrated by scipy's DOP853
# from their numbers alone (scripts/check_approx.py): their end points where their files say.
foreach(file 10N/approx.json 10N/halo-arrival/approx/approx.json
             10N/order-elevation/approx_o10_16.json 10N/order-elevation/approx_o20_32.json
             10N/order-elevation/approx_o30_45.json)
  string(MAKE_C_IDENTIFIER ${file} id)
  add_test(NAME check_approx_${id}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_approx.py
                   ${PROJECT_SOURCE_DIR}/docs/${file})
  set_tests_properties(check_approx_${id} PROPERTIES LABELS fast TIMEOUT ${fast_timeout})
endforeach()
# The ladder's committed extremals and a fuel solution from it, re-integrated the same way
# (scripts/check_indirect.py prints its verdict and exits 0 either way; check_fuel.py exits 1 on
# FAIL): 2 N's fastest family (21 revolutions) and 9 N's N_rev 6 with its touch of the bound.
foreach(file ladder/2N/n21_indirect.json ladder/9N/n6_indirect.json)
  string(MAKE_C_IDENTIFIER ${file} id)
  add_test(NAME check_indirect_${id}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_indirect.py
                   ${PROJECT_SOURCE_DIR}/docs/${file})
  set_tests_properties(check_indirect_${id} PROPERTIES LABELS fast TIMEOUT ${fast_timeout}
                       PASS_REGULAR_EXPRESSION "the file's tolerances: all met")
endforeach()
# Fuel extremals of 5 and 14 revolutions (10 N N_rev 5, 3 N N_rev 14): over 14 the bang-bang end
# point needs the finish at 1e-15 and the check at 1e-16 (shooting/README.md, "Minimum fuel: the
# finish at 1e-15").
foreach(level 10N/n5 3N/n14)
  string(MAKE_C_IDENTIFIER ${level} id)
  add_test(NAME check_fuel_ladder_${id}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_fuel.py
                   ${PROJECT_SOURCE_DIR}/docs/ladder/fuel/${level}/fuel.json)
  set_tests_properties(check_fuel_ladder_${id} PROPERTIES LABELS fast TIMEOUT ${fast_timeout})
endforeach()
# The committed ephemeris transfers re-integrated from their files' numbers with python3-erfa's
# Moon and Sun at every step and scipy's DOP853 in Sundman's s (scripts/check_ephemeris_transfer.py,
# exit 1 on FAIL): 10 N's N_rev 5 and 5 N's fastest family, N_rev 8, from 2027-01-15, and the
# minimum-fuel extremals of 10 N (N_rev 5, 12 switches) and 5 N (N_rev 8, 4 switches) from the same
# epoch, integrated across their switches (5 N's 20000 steps take ~22 s: slow).
foreach(run 10N-n5-2027-01-15 5N-n8-2027-01-15 10N-fuel-n5-2027-01-15 5N-fuel-n8-2027-01-15)
  string(MAKE_C_IDENTIFIER ${run} id)
  add_test(NAME check_ephemeris_transfer_${id}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_ephemeris_transfer.py
                   ${PROJECT_SOURCE_DIR}/docs/ephemeris/${run}/ephemeris.json)
  set_tests_properties(check_ephemeris_transfer_${id} PROPERTIES LABELS fast TIMEOUT ${fast_timeout})
endforeach()
set_tests_properties(check_ephemeris_transfer__5N_fuel_n8_2027_01_15
                     PROPERTIES LABELS slow TIMEOUT ${slow_timeout})
target_link_libraries(ephemeris_test PRIVATE ERFA::erfa)  # checks our Moon and Sun against ERFA's
