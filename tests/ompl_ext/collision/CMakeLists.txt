lastmile_add_gtest(NAME test_collision
    SOURCES PolygonTriangulationTest.cpp GridRectanglesTest.cpp CollisionWorldTest.cpp MotionCheckTest.cpp
            ShippedScenariosCollisionTest.cpp RotatedGridTest.cpp
    LIBS lastmile::ompl_ext
    LABELS collision)
