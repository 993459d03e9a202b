# Layers near other walls (thesis ch. 8, issue 5): the proximity rule, thinning from the
# top and the clearance of exposed faces, on stacks, curves and triangles built in code.
galm_test(layer_proximity_tests LayerProximityTest.cpp LIBS layers)
# Two boxes 0.1 apart with layers thicker than the gap: thinned to fit, first layer kept.
galm_test(layer_gap_tests LayerGapTest.cpp LIBS driver layers)
