# The volume fill (TetGen's header is included in this folder only).
galm_library(volume)
target_link_libraries(volume PUBLIC mesh common PRIVATE galm_tetgen)
