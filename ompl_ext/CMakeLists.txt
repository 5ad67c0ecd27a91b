# lastmile::ompl_ext: the path side. Curve engine, collision checking, state space and the planner,
# as OMPL extensions, and the path optimiser (Ceres). Each part adds its sources from its own folder
# under src/.
add_library(lastmile_ompl_ext)
lastmile_package_library(lastmile_ompl_ext ompl_ext)
target_link_libraries(lastmile_ompl_ext PUBLIC lastmile::core ompl::ompl fcl Eigen3::Eigen)
# Ceres for CurvePathOptimizer (an implementation detail: no public header includes it).
target_link_libraries(lastmile_ompl_ext PRIVATE Ceres::ceres)
lastmile_precompile_headers(lastmile_ompl_ext <Eigen/Core> <ompl/base/SpaceInformation.h> <ompl/base/OptimizationObjective.h>
                            <ompl/geometric/SimpleSetup.h> <ompl/util/Console.h>)

foreach(part curves collision spaces planner objectives util)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${part}/CMakeLists.txt)
        add_subdirectory(src/${part})
    endif()
endforeach()
