# SPDX-License-Identifier: GPL-2.0-or-later
# visp_proximity::proximity - the servo library (ViSP + Eigen, no Bullet).
add_library(proximity
  vpProximityKernel.cpp
  vpProximityErrors.cpp
  vpThinFieldSensor.cpp
  vpProximityArray.cpp
  vpFeatureProximityArray.cpp
  vpServoProximity.cpp
  vpProximityStability.cpp
  vpProximityPlaneEstimator.cpp
  vpProximityCertificate.cpp
  vpProximityPlaneDynamics.cpp
  vpProximityCalibration.cpp
)
add_library(visp_proximity::proximity ALIAS proximity)
set_target_properties(proximity PROPERTIES OUTPUT_NAME visp_proximity EXPORT_NAME proximity
                                           VERSION ${PROJECT_VERSION} SOVERSION ${VPPROX_SOVERSION})
target_include_directories(proximity PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>  # version.h
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(proximity PUBLIC visp_core visp_visual_features visp_vs Eigen3::Eigen)
vpprox_set_warnings(proximity)
# Boost.Interval (header-only, private: no installed header includes it) for the certificates'
# outward-rounded interval arithmetic; -frounding-math keeps the optimiser from moving arithmetic
# across the rounding-mode switches.
find_package(Boost 1.71 REQUIRED)
target_include_directories(proximity SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
set_source_files_properties(vpProximityCertificate.cpp PROPERTIES COMPILE_OPTIONS "-frounding-math")
install(TARGETS proximity EXPORT visp_proximity_proximityTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
