# Optimisation objectives for the planner's anytime mode, and the factory that names them.
target_sources(lastmile_ompl_ext PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/CurvatureRateObjective.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ClearanceObjective.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ObjectiveFactory.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ReversingLengthObjective.cpp
)
