# SPDX-License-Identifier: GPL-2.0-or-later
# The installed examples as a project of their own (<prefix>/share/visp_proximity/examples):
#   cmake -S <prefix>/share/visp_proximity/examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-examples && build-examples/getting_started && build-examples/servo_on_robot
# Both run the paper's case I on the simulated Panda; servo_on_robot also drives a real Panda
# through vpRobotFranka where ViSP was built with libfranka.
cmake_minimum_required(VERSION 3.16)
project(visp_proximity_examples LANGUAGES CXX)
find_package(visp_proximity 0.1 REQUIRED COMPONENTS proximity sim)
foreach(example getting_started servo_on_robot)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE visp_proximity::proximity visp_proximity::sim)
endforeach()
