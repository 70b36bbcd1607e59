# tests
vpprox_add_gtest(test_casestudy_config SOURCES test_config.cpp test_config_fuzz.cpp LIBS casestudy)

# Runner and executable tests (issue 4.6, 5.2, 6.3), each case with a 60 s timeout (each runs
# 1-5 s of simulated time, < 2 s of CPU).
vpprox_add_gtest(test_casestudy_runner TIMEOUT 60 SOURCES test_runner.cpp LIBS casestudy)
vpprox_add_gtest(test_casestudy_app TIMEOUT 60 SOURCES test_app.cpp LIBS casestudy)
# The executable under test: its path, and built before the test.
target_compile_definitions(test_casestudy_app PRIVATE VPPROX_CASE_EXE="$<TARGET_FILE:vpprox_case>")
add_dependencies(test_casestudy_app vpprox_case)
# The four readings of the normal error (issue 12).
vpprox_add_gtest(test_casestudy_normal_estimate TIMEOUT 60 SOURCES testNormalEstimate.cpp LIBS casestudy)
