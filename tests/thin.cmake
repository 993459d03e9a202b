# Multiple elements through thin sections (thesis ch. 10-14).
galm_test(thin_tests ThinTest.cpp LIBS thin model mesh)
galm_test(thin_pipeline_tests ThinPipelineTest.cpp LIBS driver thin attrib model mesh)
galm_test(thin_external_tests ThinExternalTest.cpp LIBS driver thin model mesh EXTERNAL TIMEOUT 1200)
galm_test(thin_wall_layers_tests ThinWallLayersTest.cpp LIBS driver layers thin attrib model mesh)
galm_test(thin_wall_external_tests ThinWallExternalTest.cpp LIBS driver thin attrib model mesh EXTERNAL TIMEOUT 1800)
