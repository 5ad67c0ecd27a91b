# lastmile::ompl_ext: the path side. Curve engine, collision checking, state space and the planner,
# as OMPL extensions. Each part adds its sources from its own folder under src/.
add_library(lastmile_ompl_ext)
lastmile_package_library(lastmile_ompl_ext ompl_ext)
target_link_libraries(lastmile_ompl_ext PUBLIC lastmile::core ompl::ompl fcl Eigen3::Eigen)

foreach(part curves collision spaces planner objectives util)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${part}/CMakeLists.txt)
        add_subdirectory(src/${part})
    endif()
endforeach()
