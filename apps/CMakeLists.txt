# The command line: the only place that catches all errors.
add_executable(galm main.cpp MeshCommand.cpp CheckCommand.cpp AttribCommand.cpp ThickenCommand.cpp BatchCommand.cpp)
galm_executable(galm)
target_link_libraries(galm PRIVATE driver thin attrib io surface batch CLI11::CLI11)
find_package(nlohmann_json REQUIRED)
target_link_libraries(galm PRIVATE nlohmann_json::nlohmann_json)
