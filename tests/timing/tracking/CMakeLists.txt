lastmile_add_gtest(NAME tracking_tests
    SOURCES KalmanFilterTest.cpp PredictionUncertaintyTest.cpp AssignmentTest.cpp DetectorTest.cpp
            MultiTargetTrackerTest.cpp DynamicScenariosTest.cpp
    LIBS lastmile::timing
    LABELS tracking)
