# `galm batch`: the job file, and whole batches through the command line.
galm_test(batch_tests BatchTest.cpp LIBS batch model common TIMEOUT 900)
target_compile_definitions(batch_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(batch_tests galm)
find_package(nlohmann_json REQUIRED)
target_link_libraries(batch_tests PRIVATE nlohmann_json::nlohmann_json)
