# The model layer: the only folder that includes OCCT headers.
galm_library(model)
target_link_libraries(model PUBLIC common PRIVATE ${OCCT_LIBS})
target_include_directories(model SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
