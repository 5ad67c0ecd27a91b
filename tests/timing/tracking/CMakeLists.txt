# The tracker's tests; their detections come from the harness's simulated sensor (demos/sim).
lastmile_add_gtest(NAME tracking_tests
    SOURCES KalmanFilterTest.cpp PredictionUncertaintyTest.cpp AssignmentTest.cpp
            MultiTargetTrackerTest.cpp DynamicScenariosTest.cpp
    LIBS lastmile::timing lastmile_sim
    LABELS tracking)
