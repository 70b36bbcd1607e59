# SPDX-License-Identifier: GPL-2.0-or-later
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
vpprox_add_gtest(test_proximity_certificate SOURCES testProximityCertificate.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_kernel SOURCES testProximityKernel.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_plane_estimator SOURCES testProximityPlaneEstimator.cpp LIBS proximity)
if(VPPROX_SANITIZE)
  target_compile_definitions(test_proximity_plane_estimator PRIVATE VPPROX_NO_MALLOC_HOOK)  # ASan owns malloc
endif()
# White-box tests of the fixed-size kernels behind the servo library (a private header of src/proximity).
foreach(t test_proximity_stability test_proximity_noalloc test_proximity_kernel)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/proximity)
endforeach()
vpprox_add_gtest(test_proximity_plane_dynamics SOURCES testProximityPlaneDynamics.cpp LIBS proximity)
vpprox_add_gtest(test_proximity_calibration SOURCES testProximityCalibration.cpp LIBS proximity)
