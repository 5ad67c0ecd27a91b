lastmile_add_gtest(NAME test_spaces
    SOURCES SpacesTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext spaces)
