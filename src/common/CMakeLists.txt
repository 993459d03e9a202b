galm_library(common)
target_include_directories(common PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(common PUBLIC Eigen3::Eigen PRIVATE ${TETGEN_LIBRARY})
