# Output files and reports: the VTU writer, the quality report (and, later, the Gmsh-based
# writers). One folder, one target: every .cpp here is part of `io`.
galm_library(io)
target_link_libraries(io PUBLIC mesh common PRIVATE nlohmann_json::nlohmann_json)
