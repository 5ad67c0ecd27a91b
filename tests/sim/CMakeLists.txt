lastmile_add_gtest(NAME sim_tests
    SOURCES PlannedMotionTest.cpp ClosedLoopTest.cpp
    LIBS lastmile_sim lastmile_commands nlohmann_json::nlohmann_json
    LABELS sim)
lastmile_add_gtest(NAME sim_pictures_tests SOURCES SimPicturesTest.cpp LIBS lastmile_sim lastmile_commands nlohmann_json::nlohmann_json LABELS sim)
