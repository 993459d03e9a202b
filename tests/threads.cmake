# Threads: parallel chunks and whole runs with 1, 2 and 4 threads give the same results.
galm_test(threads_tests ThreadsTest.cpp LIBS common)
target_compile_definitions(threads_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(threads_tests galm)
