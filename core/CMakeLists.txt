# lastmile::core: what the path and the timing sides share (poses, footprint, scenario model, files).
# Depends on Eigen and nlohmann-json only: never on OMPL, Ceres or FCL.
add_library(lastmile_core
    src/Pose2.cpp
    src/Footprint.cpp
    src/FileUtil.cpp
    src/MovingObstacle.cpp
    src/Trajectory.cpp
    src/Geometry2D.cpp
    src/PgmImage.cpp
    src/ScenarioIO.cpp
    src/DiskWorld.cpp
)
add_library(lastmile::core ALIAS lastmile_core)
set_target_properties(lastmile_core PROPERTIES EXPORT_NAME core OUTPUT_NAME lastmile_core)
target_include_directories(lastmile_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lastmile_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
lastmile_set_warnings(lastmile_core)

install(TARGETS lastmile_core EXPORT lastmileTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
