# The first end-to-end boundary layer: layers on a sphere in a box, prisms as tets, TetGen
# in the cavity above them (thesis ch. 4, 7.1, 7.7).
galm_test(layers_slice_tests LayerSliceTest.cpp LIBS driver layers)
