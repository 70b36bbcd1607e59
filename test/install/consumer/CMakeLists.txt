# SPDX-License-Identifier: GPL-2.0-or-later
# A user project: links the installed visp_proximity package, nothing from its source tree.
cmake_minimum_required(VERSION 3.16)
project(consumer LANGUAGES CXX)
find_package(visp_proximity 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer visp_proximity::proximity visp_proximity::sim)
# The installed package tells where its data (the Panda model) is.
target_compile_definitions(consumer PRIVATE PANDA_MODEL="${visp_proximity_DATA_DIR}/panda.yaml")
# The example the package installs as a source, built out of the tree and run on the simulator.
add_executable(servo_on_robot "${visp_proximity_DATA_DIR}/../examples/servo_on_robot.cpp")
target_link_libraries(servo_on_robot visp_proximity::proximity visp_proximity::sim)
