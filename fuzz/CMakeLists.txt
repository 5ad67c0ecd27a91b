# libFuzzer targets for the readers (scripts/fuzz.sh builds and runs them). Configured with
# -DLASTMILE_FUZZ=ON and clang; the root CMakeLists.txt then instruments everything with
# -fsanitize=fuzzer-no-link,address,undefined. Only core and the curve engine's sources are built:
# the curve table loader needs nothing of OMPL or FCL.
file(GLOB lastmile_fuzz_curve_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ompl_ext/src/curves/*.cpp)
add_library(lastmile_fuzz_curves STATIC ${lastmile_fuzz_curve_sources})
target_include_directories(lastmile_fuzz_curves PUBLIC ${PROJECT_SOURCE_DIR}/ompl_ext/include)
target_link_libraries(lastmile_fuzz_curves PUBLIC lastmile::core)

foreach(name scenario pgm map_yaml curve_table trajectory_csv)
    add_executable(fuzz_${name} Fuzz_${name}.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE LASTMILE_FUZZ_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/seeds")
    target_link_libraries(fuzz_${name} PRIVATE lastmile::core lastmile_fuzz_curves nlohmann_json::nlohmann_json)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes a small generated curve table, the curve_table target's seed.
add_executable(fuzz_make_table_seed MakeTableSeed.cpp)
target_link_libraries(fuzz_make_table_seed PRIVATE lastmile_fuzz_curves)
