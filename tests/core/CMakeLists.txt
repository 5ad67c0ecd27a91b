lastmile_add_gtest(NAME test_core
    SOURCES
        Pose2Test.cpp
        FootprintTest.cpp
        ScriptedTrajectoryTest.cpp
        TrajectoryCsvTest.cpp
        PgmImageTest.cpp
        ScenarioIOTest.cpp
        Geometry2DTest.cpp
        DiskWorldTest.cpp
        GeneratedWorldsTest.cpp
        GeneratedTrafficTest.cpp
        GeneratedParkingTest.cpp
        ShippedScenariosTest.cpp
        MapInputsTest.cpp
        InputLimitsTest.cpp
    LIBS lastmile::core nlohmann_json::nlohmann_json
    LABELS core)
