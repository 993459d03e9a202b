# The volume fill's own repairs: flat boundary triangles and bad tets, on meshes built in code.
galm_test(volume_tests VolumeRepairTest.cpp LIBS volume mesh)
galm_test(vertex_improvement_tests VertexImprovementTest.cpp LIBS volume mesh)
# TetGen in a child process: its output whole, its failures clear errors.
galm_test(tetgen_run_tests TetGenRunTest.cpp LIBS volume galm_tetgen common)
target_compile_definitions(tetgen_run_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(tetgen_run_tests galm)
# The repair passes handing their lists of bad tets on, against scans of every tet.
galm_test(fill_repair_pass_tests FillRepairPassesTest.cpp LIBS volume mesh)
