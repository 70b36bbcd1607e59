# casestudy - internal library of the case-study apps: YAML configuration and its validation,
# the scene built from it, the closed-loop runner, CSV output. Not installed.
add_library(casestudy STATIC
  vpCaseConfig.cpp
  vpCaseScene.cpp
  vpCaseRunner.cpp
  vpCasePlant.cpp
  vpClosedLoop.cpp
  vpCaseNormalEstimate.cpp
  vpCsvLog.cpp
  vpOutputFile.cpp
  vpCasePrediction.cpp
  vpSweep.cpp
  vpSweepFile.cpp
  vpSchemaDoc.cpp
)
target_include_directories(casestudy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(casestudy PUBLIC proximity sim yaml-cpp PRIVATE Eigen3::Eigen)
target_compile_definitions(casestudy PUBLIC VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}"
                                            VPPROX_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
vpprox_set_warnings(casestudy)
