# OMPL 1.5 ships a variables-only config; wrap it in an imported target so that our targets and
# the installed package link one name. /usr/include is deliberately not added as an include
# directory: as a system directory it breaks GCC's #include_next of the C headers.
if(NOT TARGET ompl::ompl)
    find_package(ompl 1.5 REQUIRED)
    list(FILTER OMPL_LIBRARIES EXCLUDE REGEX "libboost_[a-z_]+\\.so$") # libompl.so links Boost itself; the named dev symlinks may be absent
    add_library(ompl::ompl INTERFACE IMPORTED)
    set_target_properties(ompl::ompl PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIR}"
                                                INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
