# Multiple elements through thin sections (thesis ch. 10-14): opposite vertices and
# deficient paths, the stacked-wedge refinement, and the `thicken` report.
galm_library(thin)
target_link_libraries(thin PUBLIC model mesh common PRIVATE volume)
find_package(nlohmann_json REQUIRED)
target_link_libraries(thin PRIVATE nlohmann_json::nlohmann_json)
