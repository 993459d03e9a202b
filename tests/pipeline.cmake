# End-to-end tests of the surface, volume, MSH and command-line layers.
galm_test(pipeline_tests GmshTetgenTest.cpp PipelineTest.cpp MshFileTest.cpp
          LIBS driver io surface)
galm_test(cli_tests CliTest.cpp LIBS model common)
target_compile_definitions(cli_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(cli_tests galm)
galm_test(external_mesh_tests ExternalMeshTest.cpp LIBS driver io surface EXTERNAL TIMEOUT 1200)
