lastmile_add_gtest(NAME test_spaces
    SOURCES SpacesTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext spaces)
lastmile_add_gtest(NAME test_reverse_segment
    SOURCES ReverseSegmentTest.cpp ReversingSpaceTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext spaces)
