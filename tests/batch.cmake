# `galm batch`: the job file, and whole batches through the command line.
galm_test(batch_tests BatchTest.cpp LIBS batch model common TIMEOUT 900)
target_compile_definitions(batch_tests PRIVATE GALM_EXECUTABLE="$<TARGET_FILE:galm>")
add_dependencies(batch_tests galm)
find_package(nlohmann_json REQUIRED)
target_link_libraries(batch_tests PRIVATE nlohmann_json::nlohmann_json)
# The MPI task farm's test, where mpirun is installed (Debian openmpi-bin).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(batch_tests PRIVATE GALM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "mpirun not found: the batch's MPI test is not built")
endif()
