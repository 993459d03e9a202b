# Output files and reports: the VTU writer, the quality report (and, later, the Gmsh-based
# writers). One folder, one target: every .cpp here is part of `io`.
galm_library(io)
target_link_libraries(io PUBLIC mesh common PRIVATE nlohmann_json::nlohmann_json)
# CGNS through libcgns (Debian's libcgns-dev ships no CMake package: found by name).
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)
target_include_directories(io PRIVATE ${CGNS_INCLUDE_DIR})
target_link_libraries(io PRIVATE ${CGNS_LIBRARY})
