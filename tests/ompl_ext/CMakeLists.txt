foreach(part curves collision spaces planner objectives)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
        add_subdirectory(${part})
    endif()
endforeach()
lastmile_add_gtest(NAME test_path_optimizer
    SOURCES CurvePathOptimizerTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext planner)
lastmile_add_gtest(NAME test_planner_fingerprint
    SOURCES planner/PlannerFingerprintTest.cpp
    LIBS lastmile::ompl_ext
    LABELS ompl_ext planner)
