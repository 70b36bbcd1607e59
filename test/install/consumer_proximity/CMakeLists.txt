# SPDX-License-Identifier: GPL-2.0-or-later
# A user of the servo library alone: COMPONENTS proximity needs ViSP and Eigen, nothing of the
# simulator (the test configures it with -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON and without
# yaml-cpp: it must still configure, build and run).
cmake_minimum_required(VERSION 3.16)
project(consumer_proximity LANGUAGES CXX)
find_package(visp_proximity 0.1 REQUIRED COMPONENTS proximity)
if(TARGET visp_proximity::sim OR OpenCV_FOUND OR yaml-cpp_FOUND)
  message(FATAL_ERROR "COMPONENTS proximity brought the simulator or its dependencies")
endif()
if(NOT visp_proximity_proximity_FOUND)
  message(FATAL_ERROR "visp_proximity_proximity_FOUND not set")
endif()
add_executable(consumer_proximity main.cpp)
target_link_libraries(consumer_proximity visp_proximity::proximity)
