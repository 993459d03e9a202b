# The mesh pipeline as a library (used by apps and the end-to-end tests).
galm_library(driver)
target_link_libraries(driver PUBLIC layers thin surface volume model mesh attrib common)
