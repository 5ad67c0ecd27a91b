# Curve engine: cubic-curvature curves, the boundary-value solver and the curve library (lookup table).
target_sources(lastmile_ompl_ext PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/CubicCurvatureCurve.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveSolver.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveLibraryConfig.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveLibrary.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/CurveLibraryFile.cpp
)
