# Layer cells of every kind (prisms, transitions, edge and vertex blends: thesis 7.7-7.9),
# layers ended at unlayered faces (Fig. 7.15) and repaired crossovers (ch. 6), on models
# built in code.
galm_test(layer_cells_tests LayerCellsTest.cpp LIBS layers)
galm_test(layer_blends_tests LayerBlendsTest.cpp LIBS driver layers)
# The issue's real runs: layers on the cylinder head and engine block (into the part) and
# on the DLR-F6 aircraft (ending at the symmetry plane).
galm_test(layer_external_tests LayerExternalTest.cpp LIBS driver layers EXTERNAL TIMEOUT 1800)
