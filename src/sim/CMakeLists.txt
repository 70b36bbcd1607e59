# SPDX-License-Identifier: GPL-2.0-or-later
# visp_proximity::sim - Panda model, Bullet world, ray-cast proximity sensors, renderer.
# Bullet stays inside: no Bullet header in include/visp_proximity/sim.
add_library(sim
  vpPandaModel.cpp
  vpRobotPandaSim.cpp
  vpPandaCommandResolver.cpp
  vpSimJointConstraint.cpp
  vpSimProximitySensors.cpp
  vpSimKinematicEndEffector.cpp
  vpSceneRenderer.cpp
  vpSimBoard.cpp
  vpPandaPaperScene.cpp
)
add_library(visp_proximity::sim ALIAS sim)
set_target_properties(sim PROPERTIES OUTPUT_NAME visp_proximity_sim EXPORT_NAME sim
                                     VERSION ${PROJECT_VERSION} SOVERSION ${VPPROX_SOVERSION})
target_include_directories(sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OpenCV is public (vpSceneRenderer.h returns cv::Mat); Bullet and yaml-cpp are private: a consumer of
# the static library still links them ($<LINK_ONLY:...>), a consumer of the shared one does not.
target_link_libraries(sim PUBLIC proximity visp_robot opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
                          PRIVATE PkgConfig::BULLET yaml-cpp)
vpprox_set_warnings(sim)
# The joint rows repeat Bullet's arithmetic to the bit (vpSimJointConstraint.h): no fused multiply-add
# contraction there, whatever the target architecture.
set_source_files_properties(vpSimJointConstraint.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Where vpPandaModel::loadDefault() finds panda.yaml. Users of the target get the package's data
# directory as VISP_PROXIMITY_PACKAGE_DATA_DIR (read by vpPandaModel.h): the installed
# <prefix>/share/visp_proximity/data (relocated with the package), or the source data/ in this
# build tree. The library itself falls back on the configured install prefix, then the source tree.
target_compile_definitions(sim
  PUBLIC $<BUILD_INTERFACE:VISP_PROXIMITY_PACKAGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data">
         $<INSTALL_INTERFACE:VISP_PROXIMITY_PACKAGE_DATA_DIR="$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/visp_proximity/data">
  PRIVATE VPPROX_SIM_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/visp_proximity/data"
          VPPROX_SIM_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS sim EXPORT visp_proximity_simTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
