# Multiple elements through thin sections (thesis ch. 10-14).
galm_test(thin_tests ThinTest.cpp LIBS thin model mesh)
