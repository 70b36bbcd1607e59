# SPDX-License-Identifier: GPL-2.0-or-later
# tests of visp_proximity::sim
vpprox_add_gtest(test_sim_panda_model SOURCES test_panda_model.cpp LIBS sim)
vpprox_add_gtest(test_renderer SOURCES test_renderer.cpp LIBS sim)
vpprox_add_gtest(test_sim_robot SOURCES test_robot.cpp LIBS sim)
vpprox_add_gtest(test_sim_sensors SOURCES test_sensors.cpp LIBS sim)
vpprox_add_gtest(test_sim_linalg SOURCES test_sim_linalg.cpp LIBS Eigen3::Eigen)
target_include_directories(test_sim_linalg PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)  # internal header
# The joint rows against Bullet's motor and limit constraints, to the bit (internal class; Bullet).
vpprox_add_gtest(test_sim_joint_constraint SOURCES test_sim_joint_constraint.cpp LIBS sim PkgConfig::BULLET)
target_include_directories(test_sim_joint_constraint PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
vpprox_add_gtest(test_sim_kinematic SOURCES test_kinematic.cpp LIBS sim)
vpprox_add_gtest(test_sim_robot_vprobot SOURCES testRobotPandaSimVpRobot.cpp LIBS sim)
vpprox_add_gtest(test_sim_paper_scene SOURCES testPandaPaperScene.cpp LIBS sim yaml-cpp)
# Joint-limit avoidance that holds a soft limit (saturation in the null space) on the Bullet Panda.
vpprox_add_gtest(test_sim_joint_limit_hold SOURCES test_joint_limit_hold.cpp LIBS sim)
# The example apps/examples/servo_on_robot.cpp on case I: exit code 0 = the mean |e| of the last
# second is below 5 mm (it prints it).
add_test(NAME example_servo_on_robot
  COMMAND servo_on_robot --csv ${CMAKE_CURRENT_BINARY_DIR}/servo_on_robot.csv --duration 10)
set_tests_properties(example_servo_on_robot PROPERTIES TIMEOUT 300)
