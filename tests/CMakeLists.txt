# Tests: GoogleTest through ctest. Each area keeps its own list in tests/<area>.cmake.
# Tests that read the third-party CAD files in ../shared/cases/external carry the ctest
# label "external" and exist only when that folder does, so a fresh clone without it still
# passes `make test` on the project's own samples.
include(GoogleTest)

get_filename_component(GALM_EXTERNAL_CASES "${PROJECT_SOURCE_DIR}/../shared/cases/external"
                       ABSOLUTE)
if(EXISTS "${GALM_EXTERNAL_CASES}/MANIFEST.md")
  set(GALM_HAVE_EXTERNAL ON)
else()
  set(GALM_HAVE_EXTERNAL OFF)
endif()

# galm_test(NAME sources... LIBS libs... [EXTERNAL] [TIMEOUT s]): one gtest executable.
function(galm_test name)
  cmake_parse_arguments(T "EXTERNAL" "TIMEOUT" "LIBS" ${ARGN})
  if(T_EXTERNAL AND NOT GALM_HAVE_EXTERNAL)
    return()
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  galm_executable(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GALM_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
    GALM_EXTERNAL_DIR="${GALM_EXTERNAL_CASES}"
    GALM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(T_EXTERNAL)
    gtest_discover_tests(${name} PROPERTIES LABELS external TIMEOUT ${T_TIMEOUT}
                         DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT ${T_TIMEOUT}
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(area common mesh model io pipeline laws attrib manifolds growth slice repair report blends volume proximity thin batch threads)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake")
  endif()
endforeach()
