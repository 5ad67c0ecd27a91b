lastmile_add_gtest(NAME timing_tests
    SOURCES SafeIntervalTest.cpp SegmentMotionTest.cpp TimingPlannerTest.cpp ReferenceSolverTest.cpp TimingInputChecksTest.cpp
        StartWaitTest.cpp ReversingTimingTest.cpp ManeuverEnvelopeTest.cpp SpeedLimitTimingTest.cpp
    LIBS lastmile::timing lastmile_test_support
    LABELS timing)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tracking/CMakeLists.txt)
    add_subdirectory(tracking)
endif()
if(TARGET lastmile_viz) # the Fig. 7 picture lives in demos/
    lastmile_add_gtest(NAME timing_svg_tests SOURCES TimingSvgTest.cpp LIBS lastmile::timing lastmile_viz LABELS timing)
endif()
lastmile_add_gtest(NAME chain_solver_tests SOURCES ChainSolverTest.cpp LIBS lastmile::timing LABELS timing)
