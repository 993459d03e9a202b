# Benchmarks (not tests): galm against Gmsh's own mesher in the same run.
add_executable(galm-bench GalmBench.cpp)
galm_executable(galm-bench)
target_link_libraries(galm-bench PRIVATE driver surface)

add_executable(galm-bench-layers LayersBench.cpp)
galm_executable(galm-bench-layers)
target_link_libraries(galm-bench-layers PRIVATE driver surface model attrib)

add_executable(galm-bench-collisions CollisionsBench.cpp)
galm_executable(galm-bench-collisions)
target_link_libraries(galm-bench-collisions PRIVATE layers surface model attrib)

add_executable(galm-bench-thin ThinBench.cpp)
galm_executable(galm-bench-thin)
target_link_libraries(galm-bench-thin PRIVATE driver thin attrib model)

# Stage times, tets/s and peak memory of whole galm runs against TetGen alone and Gmsh's
# extrusion on the same inputs (bench/PerfBench.cpp; README "Performance").
add_executable(galm-bench-perf PerfBench.cpp)
galm_executable(galm-bench-perf)
target_link_libraries(galm-bench-perf PRIVATE surface model attrib galm_tetgen)
target_compile_definitions(galm-bench-perf PRIVATE GALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(galm-bench-perf galm)
