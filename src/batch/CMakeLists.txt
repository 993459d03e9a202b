# Batch jobs (`galm batch`): the job file, the ledger, running each job in a child process
# with its limits, and the run's summary. One folder, one target.
galm_library(batch)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(batch PUBLIC attrib common PRIVATE yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
