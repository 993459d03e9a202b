# Growth directions, growth curves and boundary layer prism templates (thesis 5.3-5.8, 6.2, 7.7).
galm_test(growth_tests GrowthDirectionTest.cpp PrismTemplatesTest.cpp LIBS layers)
