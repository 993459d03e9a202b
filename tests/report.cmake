# The boundary layer report: exact figures on a hand-made layer result, invariants on a run.
galm_test(layer_report_tests LayerReportTest.cpp LIBS driver layers nlohmann_json::nlohmann_json)
