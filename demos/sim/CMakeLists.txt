# The closed-loop harness around lastmile::replanning: the scripted world (Simulator), the simulated
# sensor (Detector), the run folder and the run summaries with their pictures.
add_library(lastmile_sim STATIC Detector.cpp Simulator.cpp RunFolder.cpp RunSummary.cpp)
target_include_directories(lastmile_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lastmile_sim PUBLIC lastmile::replanning lastmile_viz lastmile_output)
lastmile_set_warnings(lastmile_sim)
