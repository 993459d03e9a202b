# Attribute files (per-face layer specifications, sizes, thickness requests) and the node
# spacing laws. Depends on the model's interface only.
galm_library(attrib)
target_link_libraries(attrib PUBLIC model common PRIVATE yaml-cpp muparser::muparser)
