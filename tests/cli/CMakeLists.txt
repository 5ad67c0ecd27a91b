# The lastmile program as a user runs it (outputs, messages, exit statuses), and the pieces behind its
# outputs in process.
if(TARGET lastmile)
    lastmile_add_gtest(NAME cli_output_tests SOURCES CliOutputTest.cpp
        LIBS lastmile::core nlohmann_json::nlohmann_json
        LABELS cli COST 5)
    target_compile_definitions(cli_output_tests PRIVATE LASTMILE_BINARY="$<TARGET_FILE:lastmile>")
    add_dependencies(cli_output_tests lastmile)
endif()
if(TARGET lastmile_output)
    lastmile_add_gtest(NAME output_set_tests SOURCES OutputSetTest.cpp
        LIBS lastmile_output lastmile::ompl_ext nlohmann_json::nlohmann_json
        LABELS cli)
endif()
