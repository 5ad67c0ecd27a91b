# Support around OMPL itself: lastmile's output handler for OMPL's messages.
target_sources(lastmile_ompl_ext PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/OmplMessageHandler.cpp)
