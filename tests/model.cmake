# The model layer: unit tests on models built in code, and every external CAD file.
galm_test(model_tests ModelTest.cpp LIBS model)
galm_test(model_external_tests ModelExternalTest.cpp LIBS model EXTERNAL TIMEOUT 900)
