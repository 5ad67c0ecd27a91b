# lastmile::timing: safe intervals, the layered interval search and the Ceres timestamp optimiser.
# Depends on lastmile::core and Ceres only: never on OMPL, FCL or ompl_ext.
add_library(lastmile_timing
    src/TimeInterval.cpp
    src/ObstaclePrediction.cpp
    src/ScriptedObstaclePrediction.cpp
    src/ConstantVelocityPrediction.cpp
    src/PathGeometry.cpp
    src/SafeIntervalCalculator.cpp
    src/SegmentMotion.cpp
    src/TimingProblemData.cpp
    src/MinimumTraversalTime.cpp
    src/LayeredIntervalSearch.cpp
    src/TimingCosts.cpp
    src/TimingProblemBuilder.cpp
    src/TimingOptimizer.cpp
    src/TimingVerifier.cpp
    src/TimingPlanner.cpp
    src/tracking/ConstantVelocityKalmanFilter.cpp src/tracking/PredictionUncertainty.cpp src/tracking/Assignment.cpp src/tracking/RandomDraws.cpp src/tracking/Detector.cpp src/tracking/TrackerConfig.cpp src/tracking/MultiTargetTracker.cpp
)
add_library(lastmile::timing ALIAS lastmile_timing)
set_target_properties(lastmile_timing PROPERTIES EXPORT_NAME timing OUTPUT_NAME lastmile_timing)
target_include_directories(lastmile_timing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lastmile_timing PUBLIC lastmile::core Ceres::ceres)
lastmile_set_warnings(lastmile_timing)

install(TARGETS lastmile_timing EXPORT lastmileTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
