# lastmile::ompl_ext: the path side. Curve engine, collision checking, state space and the planner,
# as OMPL extensions. Each part adds its sources from its own folder under src/.
add_library(lastmile_ompl_ext)
add_library(lastmile::ompl_ext ALIAS lastmile_ompl_ext)
set_target_properties(lastmile_ompl_ext PROPERTIES EXPORT_NAME ompl_ext OUTPUT_NAME lastmile_ompl_ext)
target_include_directories(lastmile_ompl_ext PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lastmile_ompl_ext PUBLIC lastmile::core ompl::ompl fcl Eigen3::Eigen)
lastmile_set_warnings(lastmile_ompl_ext)

foreach(part curves collision spaces planner)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${part}/CMakeLists.txt)
        add_subdirectory(src/${part})
    endif()
endforeach()

install(TARGETS lastmile_ompl_ext EXPORT lastmileTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
