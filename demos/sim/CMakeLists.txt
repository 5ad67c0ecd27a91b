# The closed loop (issue 6): the 10 Hz replanning loop, the simulator and the run folder.
add_library(lastmile_sim STATIC ClosedLoopConfig.cpp CappedPrediction.cpp PlannedMotion.cpp ClosedLoopDriver.cpp MotionCorridor.cpp OcclusionPhantom.cpp
                                Simulator.cpp RunFolder.cpp RunSummary.cpp)
target_include_directories(lastmile_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lastmile_sim PUBLIC lastmile::ompl_ext lastmile::timing lastmile_viz lastmile_output)
lastmile_set_warnings(lastmile_sim)
