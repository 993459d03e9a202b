galm_library(common)
target_include_directories(common PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
# TBB runs galm's parallel chunks (common/Parallel.h); OCCT already brings it in.
find_package(TBB REQUIRED)
target_link_libraries(common PUBLIC Eigen3::Eigen PRIVATE ${TETGEN_LIBRARY} TBB::tbb)
