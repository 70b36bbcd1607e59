# SPDX-License-Identifier: GPL-2.0-or-later
# tests
vpprox_add_gtest(test_casestudy_config SOURCES test_config.cpp test_config_fuzz.cpp LIBS casestudy)

# Runner and executable tests (issue 4.6, 5.2, 6.3), each case with a 60 s timeout (each runs
# 1-5 s of simulated time, < 2 s of CPU).
vpprox_add_gtest(test_casestudy_runner TIMEOUT 60 SOURCES test_runner.cpp LIBS casestudy)
vpprox_add_gtest(test_casestudy_app TIMEOUT 60 SOURCES test_app.cpp LIBS casestudy)
# The executable under test: its path, and built before the test.
target_compile_definitions(test_casestudy_app PRIVATE VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>")
add_dependencies(test_casestudy_app vpprox_case)
# Checked and atomic writes, output-folder locks, interruptions (issue 15 items 2, 3, 5): unit tests
# of vpAtomicFile / vpOutputLock, and both executables run as child processes.
vpprox_add_gtest(test_output_safety TIMEOUT 60 SOURCES test_output_safety.cpp LIBS casestudy)
target_compile_definitions(test_output_safety PRIVATE VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>"
                                                      VPPROX_STABILITY_MAP_EXE="$<TARGET_FILE:vpprox_stability_map>")
add_dependencies(test_output_safety vpprox_case vpprox_stability_map)
# An LD_PRELOAD shim making fsync or close of a result's temporary fail with EIO.
add_library(vpprox_test_eio_shim SHARED vpTestEioShim.cpp)
target_link_libraries(vpprox_test_eio_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(test_output_safety PRIVATE VPPROX_EIO_SHIM="$<TARGET_FILE:vpprox_test_eio_shim>")
add_dependencies(test_output_safety vpprox_test_eio_shim)
# The four readings of the normal error (issue 12).
vpprox_add_gtest(test_casestudy_normal_estimate TIMEOUT 60 SOURCES testNormalEstimate.cpp LIBS casestudy)
# The closed loop on both plants (issue 13.1) and the runner's values (issue 14.2-4): each case
# runs up to 32 runs of 10 simulated s (~0.15 s of CPU each on the Panda).
vpprox_add_gtest(test_casestudy_closed_loop TIMEOUT 300 SOURCES test_closed_loop.cpp LIBS casestudy)
vpprox_add_gtest(test_casestudy_runner_values TIMEOUT 300 SOURCES test_runner_values.cpp LIBS casestudy)
# Sweeps (issue 13 items 2, 3, 5): the sweep file's rules, --jobs, resume, against vpprox_case and
# vpprox_stability_map; the executables run as child processes (short kinematic runs, 2 s Bullet runs).
vpprox_add_gtest(test_sweep TIMEOUT 120 SOURCES test_sweep.cpp LIBS casestudy)
target_compile_definitions(test_sweep PRIVATE VPPROX_SWEEP_EXE="$<TARGET_FILE:vpprox_sweep>"
                                              VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>"
                                              VPPROX_STABILITY_MAP_EXE="$<TARGET_FILE:vpprox_stability_map>")
add_dependencies(test_sweep vpprox_sweep vpprox_case vpprox_stability_map)
# The joint-space command, joint-limit avoidance and the inverse-kinematics seed rule (issue 16 item 3).
vpprox_add_gtest(test_casestudy_joint_space TIMEOUT 120 SOURCES test_joint_space.cpp LIBS casestudy)
# One schema for every input file (issue 15 item 1, Why 4, 5): config, --set, command line,
# data/panda.yaml, and the generated README tables and fuzz dictionary.
vpprox_add_gtest(test_input_schema TIMEOUT 60 SOURCES test_input_schema.cpp LIBS casestudy)
target_compile_definitions(test_input_schema PRIVATE VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>")
add_dependencies(test_input_schema vpprox_case)
# The criterion predicted without simulation (vpPredictCase, vpCasePosePlane) against the paper's
# equations written out in the test, the simulator's initial plane and the logged criterion of
# noise-free kinematic runs (~50 short runs and 12 of 10 simulated s).
vpprox_add_gtest(test_casestudy_prediction TIMEOUT 300 SOURCES test_prediction.cpp LIBS casestudy)
# The reduced plane dynamics against the kinematic plant (issue 25 item 2): 34 kinematic runs of 10 s.
vpprox_add_gtest(test_casestudy_dynamics TIMEOUT 300 SOURCES test_dynamics.cpp LIBS casestudy)
# vpprox_domain's engine: the domain file, the certificate problem of a case, certificates against
# the reduced dynamics and the kinematic plant started inside them.
vpprox_add_gtest(test_casestudy_domain TIMEOUT 300 SOURCES test_domain.cpp LIBS casestudy)
# The calibration (vpprox_calibrate's engine): the calibrated array file's round trip, the
# estimated_array_file key's and the plan file's refusals, the shipped plan on the simulated Panda.
vpprox_add_gtest(test_casestudy_calibration TIMEOUT 120 SOURCES test_calibration.cpp LIBS casestudy)
# The set-up shared by runs, the prediction and the reduced dynamics (vpCaseSetup), and the run
# CSV's row (vpRunRow): a few runs of 0.05-1 simulated s on both plants.
vpprox_add_gtest(test_casestudy_setup TIMEOUT 120 SOURCES test_setup.cpp LIBS casestudy)
