# The advancing-layers method (thesis ch. 5-7): growth curves, validity repair, prisms; the
# pipeline grows layers on closed smooth layered surfaces (no blends or transitions yet).
galm_library(layers)
target_link_libraries(layers PUBLIC model mesh attrib common)
find_package(nlohmann_json REQUIRED)
target_link_libraries(layers PRIVATE nlohmann_json::nlohmann_json)
# CGAL (header-only; exact predicates need GMP/MPFR) for the collision check only.
find_package(CGAL REQUIRED)
target_link_libraries(layers PRIVATE CGAL::CGAL)
