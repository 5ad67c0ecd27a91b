# lastmile::replanning: the closed-loop replanning loop (the paper's Fig. 3) a robot runs at 10 Hz:
# tracking, timing of the remaining path, the replan timer and the emergency stop.
# Depends on lastmile::ompl_ext (the path planner) and lastmile::timing (tracker and timing).
add_library(lastmile_replanning
    src/CycleReport.cpp
    src/PlannedMotion.cpp
    src/CappedPrediction.cpp
    src/MotionCorridor.cpp
    src/OcclusionPhantom.cpp
    src/PathPlanner.cpp
    src/ReplanningConfig.cpp
    src/ReplanningLoop.cpp
)
lastmile_package_library(lastmile_replanning replanning)
target_link_libraries(lastmile_replanning PUBLIC lastmile::ompl_ext lastmile::timing Threads::Threads)
