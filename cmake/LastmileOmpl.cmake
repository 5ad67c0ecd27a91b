# OMPL 1.5 ships a variables-only config; wrap it in an imported target so that our targets and
# the installed package link one name. /usr/include is deliberately not added as an include
# directory: as a system directory it breaks GCC's #include_next of the C headers.
#
# The find_package() runs in a function's scope: the installed lastmileConfig.cmake includes this
# file, and a project that found OMPL itself must keep its OMPL_* variables as they were (OMPL's
# config appends to OMPL_LIBRARIES on every call, and the Boost filter below is ours alone).
# Without OMPL no target is made: the project's CMakeLists stops with an error then, the installed
# package reports its ompl_ext component not found.
function(_lastmile_add_ompl_target)
    find_package(ompl 1.5 QUIET)
    if(NOT OMPL_FOUND)
        return()
    endif()
    set(libraries ${OMPL_LIBRARIES})
    # libompl.so links Boost itself; the named dev symlinks may be absent.
    list(FILTER libraries EXCLUDE REGEX "libboost_[a-z_]+\\.so$")
    list(REMOVE_DUPLICATES libraries)
    add_library(ompl::ompl INTERFACE IMPORTED)
    set_target_properties(ompl::ompl PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIR}"
                                                INTERFACE_LINK_LIBRARIES "${libraries}")
endfunction()

if(NOT TARGET ompl::ompl)
    _lastmile_add_ompl_target()
endif()
