# Growth directions, growth curves and boundary layer prism templates (thesis 5.3-5.8, 6.2, 7.7).
galm_test(growth_tests GrowthDirectionTest.cpp PrismTemplatesTest.cpp LIBS layers)
# Hybrid layers: layer prisms merged into prism cells, with pyramids (layers/HybridCells.h).
galm_test(hybrid_tests HybridCellsTest.cpp LIBS driver layers surface attrib model mesh)
galm_test(hybrid_external_tests HybridExternalTest.cpp LIBS driver io layers surface attrib model mesh EXTERNAL
          TIMEOUT 1200)
if(TARGET hybrid_external_tests)
  target_include_directories(hybrid_external_tests PRIVATE ${CGNS_INCLUDE_DIR})
  target_link_libraries(hybrid_external_tests PRIVATE ${CGNS_LIBRARY})
endif()
