galm_test(laws_tests SpacingLawsTest.cpp LIBS attrib)
