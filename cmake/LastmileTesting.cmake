# lastmile_add_gtest(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [COST <cost>])
# One GoogleTest executable; every TEST() becomes its own CTest test. COST (ctest's property, default
# 0) makes `ctest -j` start the program's tests before those of lower cost: the programs with runs of
# tens of seconds (a minute or more under the sanitizers), so that none of them starts last and
# leaves the other core idle.
function(lastmile_add_gtest)
    cmake_parse_arguments(ARG "" "NAME;COST" "SOURCES;LIBS;LABELS" ${ARGN})
    if(NOT ARG_COST)
        set(ARG_COST 0)
    endif()
    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${ARG_NAME} PRIVATE LASTMILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    lastmile_set_warnings(${ARG_NAME})
    gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600 COST ${ARG_COST})
endfunction()
