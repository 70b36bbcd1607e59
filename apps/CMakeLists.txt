# SPDX-License-Identifier: GPL-2.0-or-later
# The executables: thin front ends over the libraries.
add_executable(vpprox_case vpprox_case.cpp)
target_link_libraries(vpprox_case PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_case)

add_executable(vpprox_stability_map vpprox_stability_map.cpp)
target_link_libraries(vpprox_stability_map PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_stability_map)

# vpprox_sweep: one machine's threads, shards, and (when CMake finds MPI) the ranks of an MPI job.
add_executable(vpprox_sweep vpprox_sweep.cpp vpSweepMpi.cpp)
target_link_libraries(vpprox_sweep PRIVATE casestudy CLI11::CLI11)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(vpprox_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vpprox_sweep PRIVATE VPPROX_HAVE_MPI)
  message(STATUS "vpprox_sweep: MPI mode on (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "vpprox_sweep: MPI not found, the MPI mode is unavailable (install libopenmpi-dev)")
endif()
vpprox_set_warnings(vpprox_sweep)

# vpprox_domain: sampled, certified and robust convergence domains and error budgets.
add_executable(vpprox_domain vpprox_domain.cpp)
target_link_libraries(vpprox_domain PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_domain)

# vpprox_calibrate: calibration plans, their execution on the simulated Panda, solves of recorded logs.
add_executable(vpprox_calibrate vpprox_calibrate.cpp)
target_link_libraries(vpprox_calibrate PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_calibrate)

# Example (issue 17, item 4): the proximity servo loop against vpRobot, on the simulated Panda (and
# on vpRobotFranka where ViSP has libfranka). Built with the project; installed as a source example
# (by the top-level CMakeLists.txt, also without the tools).
add_executable(servo_on_robot examples/servo_on_robot.cpp)
target_link_libraries(servo_on_robot PRIVATE proximity sim)
vpprox_set_warnings(servo_on_robot)

# Installed tools, with the configuration and the scripts beside the data (README, "Installing").
install(TARGETS vpprox_case vpprox_stability_map vpprox_sweep vpprox_domain vpprox_calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
