lastmile_add_gtest(NAME test_objectives SOURCES ObjectivesTest.cpp LIBS lastmile::ompl_ext LABELS ompl_ext planner)
