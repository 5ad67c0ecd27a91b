lastmile_add_gtest(NAME timing_tests
    SOURCES SafeIntervalTest.cpp SegmentMotionTest.cpp TimingPlannerTest.cpp ReferenceSolverTest.cpp
    LIBS lastmile::timing
    LABELS timing)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tracking/CMakeLists.txt)
    add_subdirectory(tracking)
endif()
