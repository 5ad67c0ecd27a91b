# lastmile_package_library(<target> <export-name>): the shared conventions of lastmile's installed
# libraries: alias lastmile::<export-name>, public headers in <folder>/include, the warning policy,
# and installation into the export of its own package component (lastmile-<export-name>-targets.cmake),
# so that find_package(lastmile COMPONENTS timing) needs only what the timing side needs.
function(lastmile_package_library target export_name)
    add_library(lastmile::${export_name} ALIAS ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name} OUTPUT_NAME ${target})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    lastmile_set_warnings(${target})
    install(TARGETS ${target} EXPORT lastmile_${export_name}_targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT lastmile_${export_name}_targets NAMESPACE lastmile:: FILE lastmile-${export_name}-targets.cmake
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lastmile)
endfunction()
