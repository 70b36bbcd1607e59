# tests of visp_proximity::sim
vpprox_add_gtest(test_sim_panda_model SOURCES test_panda_model.cpp LIBS sim)
vpprox_add_gtest(test_renderer SOURCES test_renderer.cpp LIBS sim)
vpprox_add_gtest(test_sim_robot SOURCES test_robot.cpp LIBS sim)
vpprox_add_gtest(test_sim_sensors SOURCES test_sensors.cpp LIBS sim)
vpprox_add_gtest(test_sim_linalg SOURCES test_sim_linalg.cpp LIBS Eigen3::Eigen)
target_include_directories(test_sim_linalg PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)  # internal header
