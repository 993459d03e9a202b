# The mesh database: depends on common only (never on OCCT or the model).
galm_library(mesh)
target_link_libraries(mesh PUBLIC common)
