# Batch jobs (`galm batch`): the job file, the ledger, running each job in a child process
# with its limits, and the run's summary. One folder, one target.
galm_library(batch)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(batch PUBLIC attrib common PRIVATE io yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
# The MPI task farm (`mpirun -n K galm batch`), where CMake finds MPI (Debian libopenmpi-dev).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(batch PRIVATE MPI::MPI_CXX)
  target_compile_definitions(batch PRIVATE GALM_HAVE_MPI)
else()
  message(STATUS "MPI not found: galm batch runs on one machine only (no mpirun task farm)")
endif()
