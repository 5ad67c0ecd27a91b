# Collision checking: the circle footprint against the static obstacles, in FCL.
target_sources(lastmile_ompl_ext PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/CollisionWorld.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/PolygonTriangulation.cpp
)
