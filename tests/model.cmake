# The model layer: unit tests on models built in code, and every external CAD file.
galm_test(model_tests ModelTest.cpp LIBS model)
galm_test(model_external_tests ModelExternalTest.cpp LIBS model EXTERNAL TIMEOUT 900)
# A model cut by ruled faces inside its region (thin walls cut out of thick parts).
galm_test(split_model_tests SplitModelTest.cpp LIBS model)
