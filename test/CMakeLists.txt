# SPDX-License-Identifier: GPL-2.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)
# Helper: one GoogleTest executable registered with ctest (each TEST a ctest case), with a
# per-test TIMEOUT (seconds, default 600).
function(vpprox_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  target_compile_definitions(${name} PRIVATE VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}"
                                             VPPROX_BINARY_DIR="${PROJECT_BINARY_DIR}" VPPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vpprox_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
endfunction()
add_subdirectory(proximity)
add_subdirectory(sim)
add_subdirectory(casestudy)
# The SPDX line of the LICENSE in every source file (issue 19).
add_test(NAME spdx_lines COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_spdx.sh ${PROJECT_SOURCE_DIR})
# scripts/update_schema_docs.sh regenerates the schema-generated texts (docs/configuration.md tables, fuzz
# dictionary, paper.yaml's key comments) on a copy: unchanged when current, rewritten when stale.
# vpprox_domain end to end on a small domain file, its maps and its first refusals.
add_test(NAME domain_smoke COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_domain_smoke.sh $<TARGET_FILE:vpprox_domain>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(domain_smoke PROPERTIES TIMEOUT 300)
# vpprox_calibrate end to end: plan, run, the calibrated array in vpprox_case, solve, refusals.
add_test(NAME calibrate_smoke COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_calibrate_smoke.sh
         $<TARGET_FILE:vpprox_calibrate> $<TARGET_FILE:vpprox_case> ${PROJECT_SOURCE_DIR})
set_tests_properties(calibrate_smoke PROPERTIES TIMEOUT 300)
add_test(NAME update_schema_docs COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_update_schema_docs.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_subdirectory(install)
if(VPPROX_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
# scripts/plot_results.py (issue 19, item 4): renders the paper-layout figures from a small synthetic
# results folder (README CSV contract) and checks the files, their size at the given dpi, that they
# are not blank, --help and the refusals. Needs Debian's python3-matplotlib (scripts/setup.sh); the
# python3 first on PATH may be another interpreter, hence the absolute path.
if(EXISTS /usr/bin/python3)
  add_test(NAME scripts_plot_results COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_plot_results.py)
  set_tests_properties(scripts_plot_results PROPERTIES TIMEOUT 600)
  # scripts/plot_sweep.py on a small sweep made by the built vpprox_sweep (its points.csv as it is
  # today), with the axis labels and the title read from the schema comments and the sweep.
  if(TARGET vpprox_sweep)
    add_test(NAME scripts_plot_sweep COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_plot_sweep.py
             $<TARGET_FILE:vpprox_sweep>)
    set_tests_properties(scripts_plot_sweep PROPERTIES TIMEOUT 600)
  endif()
endif()
# vpprox_sweep beyond one machine (issue 18): mpirun -np 1, 2, 3 and three merged shards give the
# --jobs 1 bytes; a rank killed mid-sweep keeps the finished point-runs and the rerun resumes them.
# Not in the sanitizer build: Open MPI is not instrumented (its transport's allocations would be
# reported, not ours); the engine's paths under MPI are those of the thread pool, which test_sweep
# runs under the sanitizers.
if(NOT VPPROX_SANITIZE)
  add_test(NAME sweep_mpi COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_sweep_mpi.sh $<TARGET_FILE:vpprox_sweep>
                                  ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_mpi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # A rank lost before anything was written: rank 0 says nothing was kept (not a journal that does
  # not exist), and writes nothing.
  add_test(NAME sweep_mpi_rank_lost_early
           COMMAND ${PROJECT_SOURCE_DIR}/test/scripts/test_sweep_mpi_rank_lost_early.sh $<TARGET_FILE:vpprox_sweep>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_mpi_rank_lost_early PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
endif()
