# Benchmarks (not tests): galm against Gmsh's own mesher in the same run.
add_executable(galm-bench GalmBench.cpp)
galm_executable(galm-bench)
target_link_libraries(galm-bench PRIVATE driver surface)
