# Layers near other walls (thesis ch. 8, issue 5): the proximity rule, thinning from the
# top and the clearance of exposed faces, on stacks, curves and triangles built in code.
galm_test(layer_proximity_tests LayerProximityTest.cpp LIBS layers)
# Two boxes 0.1 apart with layers thicker than the gap: thinned to fit, first layer kept.
galm_test(layer_gap_tests LayerGapTest.cpp LIBS driver layers)
# Plates, a slot, a sphere near a wall, a pocket and two boxes: the whole pipeline, and the
# cavity left for the fill checked for crossing faces by brute force.
galm_test(layer_collision_cases_tests LayerCollisionCasesTest.cpp LIBS driver layers)
# The collision index of the local re-checks against whole checks.
galm_test(collision_index_tests CollisionIndexTest.cpp LIBS layers)
galm_test(folded_faces_tests FoldedFacesTest.cpp LIBS layers)
# Layers meeting faces without layers (issue 17): a box on a floor, a cylinder through a
# plane at 90 and 60 degrees, a pipe with inlet and outlet; boundary growth curves on those
# faces and the faces retriangulated around them.
galm_test(layer_junction_tests LayerJunctionTest.cpp LIBS driver layers surface)
# The same on the real CAD (label external): wings on symmetry planes, a pipe's inlet and
# outlet, an aircraft across block interfaces.
galm_test(layer_junction_external_tests LayerJunctionExternalTest.cpp LIBS driver layers EXTERNAL TIMEOUT 1800)
# The fill's refinement beside the layers: the size field, what a thin slab asks for, and
# the pipeline meshing it again finer.
galm_test(fill_sizing_tests FillSizingTest.cpp LIBS driver layers surface)
