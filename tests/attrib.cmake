# Attribute files: expressions, selections, validation with located errors, fuzzing of the
# reader, the `galm attrib` command, and per-face sizes on a real case.
galm_test(attrib_tests AttribTest.cpp AttribFuzzTest.cpp LIBS attrib model common)
galm_test(attrib_cli_tests AttribCliTest.cpp LIBS model common)
target_compile_definitions(attrib_cli_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(attrib_cli_tests galm)
galm_test(attrib_external_tests AttribExternalTest.cpp LIBS driver attrib surface EXTERNAL
          TIMEOUT 900)
