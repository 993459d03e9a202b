# The advancing-layers method (thesis ch. 5-8): growth curves, validity repair, prisms,
# blends and transitions, proximity and the repair of layers that run into each other.
galm_library(layers)
target_link_libraries(layers PUBLIC model mesh attrib common)
find_package(nlohmann_json REQUIRED)
target_link_libraries(layers PRIVATE nlohmann_json::nlohmann_json)
# CGAL (header-only; exact predicates need GMP/MPFR) for the collision check and the ray
# casts of the proximity rule; Boost.Geometry's R-tree (header-only) for the collision
# repair's local re-checks.
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
target_link_libraries(layers PRIVATE CGAL::CGAL Boost::headers)
