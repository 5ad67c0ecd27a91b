lastmile_add_gtest(NAME test_planner
    SOURCES PlannerTest.cpp PlanarGridNearestNeighborsTest.cpp CurvePathShortcutterTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext planner)
if(TARGET lastmile_commands)
    lastmile_add_gtest(NAME test_plan_cli
        SOURCES PlanCliTest.cpp
        LIBS lastmile_commands lastmile_test_support
        LABELS ompl_ext planner cli)
endif()
lastmile_add_gtest(NAME test_anytime_planner SOURCES AnytimeCurveBiRRTTest.cpp LIBS lastmile::ompl_ext LABELS ompl_ext planner)
lastmile_add_gtest(NAME test_generated_worlds_solvable SOURCES GeneratedWorldsSolvableTest.cpp LIBS lastmile::ompl_ext
                   LABELS ompl_ext planner)
lastmile_add_gtest(NAME test_scenario_planning SOURCES ScenarioPlanningTest.cpp LIBS lastmile::ompl_ext LABELS ompl_ext planner)
lastmile_add_gtest(NAME test_reversing_planner SOURCES ReversingTest.cpp LIBS lastmile::ompl_ext LABELS ompl_ext planner)
lastmile_add_gtest(NAME test_free_space_route SOURCES FreeSpaceRouteTest.cpp LIBS lastmile::ompl_ext LABELS ompl_ext planner)
