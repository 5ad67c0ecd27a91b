# lastmile::core: what the path and the timing sides share (poses, footprint, scenario model, files).
# Depends on Eigen, nlohmann-json and yaml-cpp only: never on OMPL, Ceres or FCL.
add_library(lastmile_core
    src/Pose2.cpp
    src/Footprint.cpp
    src/FileUtil.cpp
    src/MovingObstacle.cpp
    src/Trajectory.cpp
    src/Geometry2D.cpp
    src/InputLimits.cpp
    src/PgmImage.cpp
    src/RosMapYaml.cpp
    src/ScenarioIO.cpp
    src/ScenarioJsonWriter.cpp
    src/DiskWorld.cpp
    src/GridRectangles.cpp
    src/GeneratedWorlds.cpp
    src/GeneratedTraffic.cpp
    src/GeneratedParking.cpp
)
lastmile_package_library(lastmile_core core)
target_link_libraries(lastmile_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
