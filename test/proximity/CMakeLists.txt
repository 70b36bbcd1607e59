# Tests of the servo library (issue 2).
vpprox_add_gtest(test_proximity_sensor SOURCES testThinFieldSensor.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_array SOURCES testProximityArray.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_servo SOURCES testServoProximity.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_feature SOURCES testFeatureProximityArray.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_stability SOURCES testProximityStability.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_noalloc SOURCES testServoNoAlloc.cpp LIBS proximity)
if(VPPROX_SANITIZE)
  target_compile_definitions(test_proximity_noalloc PRIVATE VPPROX_NO_MALLOC_HOOK)  # ASan owns malloc
endif()
vpprox_add_gtest(test_proximity_kernel SOURCES testProximityKernel.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_plane_estimator SOURCES testProximityPlaneEstimator.cpp LIBS proximity)
if(VPPROX_SANITIZE)
  target_compile_definitions(test_proximity_plane_estimator PRIVATE VPPROX_NO_MALLOC_HOOK)  # ASan owns malloc
endif()
