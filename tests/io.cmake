# src/io: the quality report and the VTU writer, on small meshes built in code.
galm_test(io_tests QualityReportTest.cpp VtuWriterTest.cpp Su2WriterTest.cpp LIBS io nlohmann_json::nlohmann_json)
