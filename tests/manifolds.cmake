galm_test(manifolds_tests MeshManifoldsTest.cpp LIBS layers driver)
