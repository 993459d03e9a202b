cmake_minimum_required(VERSION 3.25)
project(galm VERSION 0.1.0 LANGUAGES CXX)

# galm: CAD-integrated anisotropic tetrahedral mesher. One library target per folder; the
# link graph below is the architecture (see ../shared/design/ARCHITECTURE.md):
#   common <- model (OCCT) ; common <- mesh ; model,mesh <- surface (Gmsh) ;
#   mesh <- volume (TetGen) ; mesh,surface <- io ; everything <- apps.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No fused multiply-adds: the predicates' error bounds (common/Predicates.h) assume every
# product is rounded, and the same mesh on every machine needs the same roundings.
add_compile_options(-ffp-contract=off)

find_package(OpenCASCADE CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)

# Gmsh and TetGen ship no CMake config in Debian: import them by hand.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(galm_gmsh INTERFACE)
target_include_directories(galm_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(galm_gmsh INTERFACE ${GMSH_LIBRARY})

find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
add_library(galm_tetgen INTERFACE)
target_include_directories(galm_tetgen SYSTEM INTERFACE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(galm_tetgen INTERFACE TETLIBRARY)
target_link_libraries(galm_tetgen INTERFACE ${TETGEN_LIBRARY})

# Link-order hazard: libgmsh.so exports its own modified copy of TetGen's tetgenmesh class.
# libtet must come before libgmsh in every executable's DT_NEEDED list, or TetGen's calls
# bind to Gmsh's copy and corrupt the heap. galm_executable() guarantees that order and
# tests/GmshTetgenTest.cpp guards it.
function(galm_executable target)
  target_link_libraries(${target} PRIVATE -Wl,--no-as-needed ${TETGEN_LIBRARY} ${GMSH_LIBRARY})
endfunction()

set(OCCT_LIBS TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO
    TKShHealing TKBool TKXSBase TKSTEP TKSTEPBase TKSTEPAttr TKIGES TKXCAF TKXDESTEP
    TKXDEIGES TKLCAF TKCAF TKCDF)

# galm_library(NAME): the folder's library is every .cpp in it (one folder, one target).
function(galm_library name)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  add_library(${name} STATIC ${sources})
endfunction()

add_subdirectory(src/common)
add_subdirectory(model)
add_subdirectory(mesh)
add_subdirectory(attrib)
add_subdirectory(src/surface)
add_subdirectory(src/volume)
add_subdirectory(src/io)
add_subdirectory(src/layers)
add_subdirectory(src/thin)
add_subdirectory(src/driver)
add_subdirectory(src/batch)
add_subdirectory(apps)
add_subdirectory(bench)

option(GALM_BUILD_TESTS "Build the tests" ON)
if(GALM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
