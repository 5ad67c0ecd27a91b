# The modified bi-RRT planner and its samplers, goal region and shared curve library.
target_sources(lastmile_ompl_ext PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveLibraryCache.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/EllipseSampler.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/GaussianMixtureSampler.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/PoseGoalRegion.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveBiRRTSampler.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveEntrySelector.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/TreeConnector.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveRoutePath.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveBiRRT.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvePathValidation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvePathShortcutter.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvePathOptimizer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ScenarioSetup.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/FreeSpaceRoute.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/RouteGuideSampler.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ScenarioPlanning.cpp
)
