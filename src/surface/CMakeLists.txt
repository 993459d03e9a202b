# Everything that talks to Gmsh: the session object, the surface mesher and MSH files.
# (Gmsh's header is included in this folder only.)
galm_library(surface)
target_link_libraries(surface PUBLIC model mesh common PRIVATE galm_gmsh)
