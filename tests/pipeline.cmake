# End-to-end tests of the surface, volume, MSH and command-line layers.
galm_test(pipeline_tests GmshTetgenTest.cpp PipelineTest.cpp MshFileTest.cpp
          LIBS driver io surface)
# Folded surface triangles found and unfolded by edge swaps: fans built in code, and the
# benchmark's sphere at 800k wall triangles (about a minute).
galm_test(surface_fold_tests SurfaceFoldsTest.cpp LIBS surface model mesh)
galm_test(cli_tests CliTest.cpp LIBS model common)
target_compile_definitions(cli_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(cli_tests galm)
galm_test(external_mesh_tests ExternalMeshTest.cpp LIBS driver io surface EXTERNAL TIMEOUT 1200)
# The OpenFOAM writer, checked by OpenFOAM's checkMesh where Debian's openfoam is installed.
find_program(GALM_CHECKMESH checkMesh)
find_file(GALM_FOAM_BASHRC bashrc PATHS /usr/share/openfoam/etc /usr/lib/openfoam/etc NO_DEFAULT_PATH)
if(GALM_CHECKMESH AND GALM_FOAM_BASHRC)
  galm_test(foam_tests FoamWriterTest.cpp LIBS driver io attrib model mesh)
  target_compile_definitions(foam_tests PRIVATE GALM_CHECKMESH="${GALM_CHECKMESH}"
                             GALM_FOAM_BASHRC="${GALM_FOAM_BASHRC}")
else()
  message(STATUS "checkMesh (Debian openfoam) not found: the OpenFOAM writer's checkMesh tests are not built")
endif()
# The CGNS writer, checked by cgnscheck where Debian's cgns-convert is installed.
find_program(GALM_CGNSCHECK cgnscheck)
if(GALM_CGNSCHECK)
  galm_test(cgns_tests CgnsWriterTest.cpp LIBS driver io attrib model mesh)
  target_compile_definitions(cgns_tests PRIVATE GALM_CGNSCHECK="${GALM_CGNSCHECK}")
  target_include_directories(cgns_tests PRIVATE ${CGNS_INCLUDE_DIR})
  target_link_libraries(cgns_tests PRIVATE ${CGNS_LIBRARY})
else()
  message(STATUS "cgnscheck (Debian cgns-convert) not found: the CGNS writer's cgnscheck tests are not built")
endif()
galm_test(bulk_build_tests BulkBuildTest.cpp LIBS driver)
# Scale invariance: a model at another scale (model/Scaled.h), meshed alike.
galm_test(scale_tests ScaleInvarianceTest.cpp LIBS driver attrib model TIMEOUT 1200)
