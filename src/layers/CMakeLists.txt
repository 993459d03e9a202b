# The advancing-layers method (thesis ch. 5-7): being built; not yet called by the pipeline.
galm_library(layers)
target_link_libraries(layers PUBLIC model mesh attrib common)
