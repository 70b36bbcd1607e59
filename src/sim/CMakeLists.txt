# visp_proximity::sim - Panda model, Bullet world, ray-cast proximity sensors, renderer.
# Bullet stays inside: no Bullet header in include/visp_proximity/sim.
add_library(sim
  vpPandaModel.cpp
  vpRobotPandaSim.cpp
  vpSimProximitySensors.cpp
  vpSimKinematicEndEffector.cpp
  vpSceneRenderer.cpp
)
add_library(visp_proximity::sim ALIAS sim)
set_target_properties(sim PROPERTIES OUTPUT_NAME visp_proximity_sim EXPORT_NAME sim)
target_include_directories(sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sim PUBLIC proximity visp_robot opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
                          PRIVATE PkgConfig::BULLET yaml-cpp)
vpprox_set_warnings(sim)
install(TARGETS sim EXPORT visp_proximityTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
