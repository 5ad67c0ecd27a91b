# The (x, y, theta, kappa) state space, its validity checker and motion validator, and the propagator.
target_sources(lastmile_ompl_ext PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveSegment.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvatureStateSpace.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/FootprintValidityChecker.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveMotionValidator.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvePoseChain.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveEndPoseCache.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveStatePropagator.cpp
)
