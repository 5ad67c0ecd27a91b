# The closed-loop harness: the simulated sensor, `lastmile simulate` and the pictures.
lastmile_add_gtest(NAME sim_tests
    SOURCES DetectorTest.cpp SimulateCliTest.cpp StandingAccountingTest.cpp
    LIBS lastmile_sim lastmile_commands nlohmann_json::nlohmann_json
    LABELS sim COST 5)
lastmile_add_gtest(NAME sim_pictures_tests SOURCES SimPicturesTest.cpp LIBS lastmile_sim lastmile_commands nlohmann_json::nlohmann_json LABELS sim)
