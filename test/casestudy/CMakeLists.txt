# tests
vpprox_add_gtest(test_casestudy_config SOURCES test_config.cpp test_config_fuzz.cpp LIBS casestudy)
