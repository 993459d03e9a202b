# Validity repair of growth curves (thesis ch. 6): smoothing, shrinking, pruning.
galm_test(repair_tests GrowthCurveRepairTest.cpp LIBS layers)
