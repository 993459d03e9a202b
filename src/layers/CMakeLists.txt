# The advancing-layers method (thesis ch. 5-7): growth curves, validity repair, prisms; the
# pipeline grows layers on closed smooth layered surfaces (no blends or transitions yet).
galm_library(layers)
target_link_libraries(layers PUBLIC model mesh attrib common)
