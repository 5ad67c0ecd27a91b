lastmile_add_gtest(NAME test_planner
    SOURCES PlannerTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext planner)
if(TARGET lastmile_viz)
    lastmile_add_gtest(NAME test_plan_cli
        SOURCES PlanCliTest.cpp ${PROJECT_SOURCE_DIR}/demos/PlanCommand.cpp ${PROJECT_SOURCE_DIR}/demos/PlanSvg.cpp
        LIBS lastmile::ompl_ext lastmile_viz Boost::program_options
        LABELS ompl_ext planner cli)
endif()
