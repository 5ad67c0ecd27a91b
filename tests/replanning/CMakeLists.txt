# The replanning loop: its pieces against closed forms, its state machine with injected planners,
# and whole runs in the simulated closed loop (the harness of demos/sim) judged independently.
lastmile_add_gtest(NAME replanning_tests
    SOURCES QuietPlanner.cpp PlannedMotionTest.cpp PathPlannerTest.cpp StateMachineTest.cpp ClosedLoopTest.cpp
    LIBS lastmile::replanning lastmile_sim nlohmann_json::nlohmann_json
    LABELS replanning)
# A simulated run replays bit for bit under the counted work budget, however slow the host.
lastmile_add_gtest(NAME replay_tests SOURCES QuietPlanner.cpp ReplayTest.cpp LIBS lastmile::replanning lastmile_sim
    LABELS replanning)
