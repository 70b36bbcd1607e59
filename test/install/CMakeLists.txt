# Installs the project into a temporary prefix, then configures, builds and runs a consumer
# project that uses find_package(visp_proximity) - the ViSP-extension contract of issue 2.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DBUILD_TYPE=$<CONFIG>
    -DSANITIZE=${VPPROX_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
