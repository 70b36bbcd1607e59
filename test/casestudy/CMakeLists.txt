# tests
vpprox_add_gtest(test_casestudy_config SOURCES test_config.cpp test_config_fuzz.cpp LIBS casestudy)

# Runner and executable tests (issue 4.6, 5.2, 6.3). Registered like vpprox_add_gtest, but with a
# per-test TIMEOUT that fits them (each runs 1-5 s of simulated time, < 2 s of CPU).
function(vpprox_add_casestudy_gtest name timeout)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  target_compile_definitions(${name} PRIVATE VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}"
                                             VPPROX_BINARY_DIR="${PROJECT_BINARY_DIR}" VPPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vpprox_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
endfunction()
vpprox_add_casestudy_gtest(test_casestudy_runner 60 SOURCES test_runner.cpp LIBS casestudy)
vpprox_add_casestudy_gtest(test_casestudy_app 60 SOURCES test_app.cpp LIBS casestudy)
# The executable under test: its path, and built before the test.
target_compile_definitions(test_casestudy_app PRIVATE VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>")
add_dependencies(test_casestudy_app vpprox_case)
