# lastmile::timing: safe intervals, the layered interval search and the Ceres timestamp optimiser.
# Depends on lastmile::core and Ceres only: never on OMPL, FCL or ompl_ext.
add_library(lastmile_timing
    src/TimeInterval.cpp
    src/ObstaclePrediction.cpp
    src/ScriptedObstaclePrediction.cpp
    src/ConstantVelocityPrediction.cpp
    src/ManeuverEnvelopePrediction.cpp
    src/PathGeometry.cpp
    src/SafeIntervalCalculator.cpp
    src/SegmentMotion.cpp
    src/TimingProblemData.cpp
    src/MinimumTraversalTime.cpp
    src/LayeredIntervalSearch.cpp
    src/TimingCosts.cpp
    src/TimingProblemBuilder.cpp
    src/ChainLevenbergMarquardt.cpp
    src/TimingOptimizer.cpp
    src/TimingVerifier.cpp
    src/TimingPlanner.cpp
    src/tracking/ConstantVelocityKalmanFilter.cpp
    src/tracking/PredictionUncertainty.cpp
    src/tracking/Assignment.cpp
    src/tracking/RandomDraws.cpp
    src/tracking/TrackerConfig.cpp
    src/tracking/MultiTargetTracker.cpp
)
lastmile_package_library(lastmile_timing timing)
target_link_libraries(lastmile_timing PUBLIC lastmile::core Ceres::ceres)
lastmile_precompile_headers(lastmile_timing <Eigen/Core> <ceres/problem.h> <ceres/solver.h> <ceres/sized_cost_function.h>)
