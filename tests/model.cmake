# The model layer: unit tests on models built in code, and every external CAD file.
galm_test(model_tests ModelTest.cpp LIBS model)
galm_test(model_external_tests ModelExternalTest.cpp LIBS model EXTERNAL TIMEOUT 900)
# A model cut by ruled faces inside its region (thin walls cut out of thick parts).
galm_test(split_model_tests SplitModelTest.cpp LIBS model)
# Corrupted CAD files (truncated, bytes overwritten) end in a clean error or a valid mesh.
galm_test(cad_fuzz_tests CadFuzzTest.cpp LIBS model common TIMEOUT 900)
target_compile_definitions(cad_fuzz_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(cad_fuzz_tests galm)
if(GALM_HAVE_EXTERNAL)
  galm_test(cad_fuzz_external_tests CadFuzzTest.cpp LIBS model common EXTERNAL TIMEOUT 3000)
  target_compile_definitions(cad_fuzz_external_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>"
                             GALM_FUZZ_EXTERNAL)
  add_dependencies(cad_fuzz_external_tests galm)
endif()
