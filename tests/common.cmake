galm_test(common_tests CommonTest.cpp LIBS common)
