galm_test(mesh_tests MeshTest.cpp VerifyTest.cpp ModifyTest.cpp LIBS mesh)
