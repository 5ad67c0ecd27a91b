# The replanning loop: its pieces against closed forms, its state machine with injected planners,
# and whole runs in the simulated closed loop (the harness of demos/sim) judged independently.
lastmile_add_gtest(NAME replanning_tests
    SOURCES QuietPlanner.cpp PlannedMotionTest.cpp PathPlannerTest.cpp StateMachineTest.cpp ClosedLoopTest.cpp
    LIBS lastmile::replanning lastmile_sim lastmile_test_support nlohmann_json::nlohmann_json
    LABELS replanning COST 30)
# Every shipped dynamic scenario x seeds and the robustness conditions, driven traces judged by the
# independent TrajectoryJudge; one ctest test per run (gtest_discover_tests), so `ctest -j` spreads them
# (`ctest -R ClosedLoopJudged`).
lastmile_add_gtest(NAME replanning_judged_tests
    SOURCES ClosedLoopJudgedTest.cpp
    LIBS lastmile::replanning lastmile_sim lastmile_test_support
    LABELS replanning COST 10)
# A simulated run replays bit for bit under the counted work budget, however slow the host.
lastmile_add_gtest(NAME replay_tests SOURCES QuietPlanner.cpp ReplayTest.cpp LIBS lastmile::replanning lastmile_sim
    LABELS replanning COST 5)
