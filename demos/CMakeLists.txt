# Pictures: a small SVG writer shared by every command that draws.
add_library(lastmile_viz STATIC SvgCanvas.cpp StaticObstacleSvg.cpp PlotPanel.cpp TimingSvg.cpp ProfileSvg.cpp BoxPlotSvg.cpp SampleStatistics.cpp PngExport.cpp)
target_include_directories(lastmile_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lastmile_viz PUBLIC Eigen3::Eigen lastmile::timing)
lastmile_set_warnings(lastmile_viz)

# What the commands' JSON and CSV outputs share: numbers, string escaping, CSV quoting.
add_library(lastmile_output STATIC OutputFormat.cpp)
target_include_directories(lastmile_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lastmile_output PUBLIC lastmile::core nlohmann_json::nlohmann_json)
lastmile_set_warnings(lastmile_output)

add_subdirectory(sim)

# The subcommands, one *Command.cpp each, as a library the program and the CLI tests share.
add_library(lastmile_commands STATIC CommandLine.cpp CurvesCommand.cpp PlanCommand.cpp PlanSvg.cpp SimulateCommand.cpp)
target_include_directories(lastmile_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lastmile_commands PUBLIC lastmile::ompl_ext lastmile::timing lastmile_viz lastmile_sim lastmile_output Boost::program_options)
target_compile_definitions(lastmile_commands PRIVATE LASTMILE_DEFAULT_SIM_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/dynamic/cross.json")
lastmile_set_warnings(lastmile_commands)

# The lastmile command-line program.
add_executable(lastmile lastmile.cpp)
target_link_libraries(lastmile PRIVATE lastmile_commands)
lastmile_set_warnings(lastmile)
install(TARGETS lastmile RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_executable(ompl_app_example ompl_app_example.cpp)
target_link_libraries(ompl_app_example PRIVATE lastmile::ompl_ext)
