galm_test(common_tests CommonTest.cpp LIBS common)
galm_test(spatial_order_tests SpatialOrderTest.cpp LIBS common)
