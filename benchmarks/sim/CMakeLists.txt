# Closed-loop benchmark: the shipped dynamic scenarios x 100 seeds and the robustness sets.
lastmile_add_benchmark(NAME bench_closed_loop SOURCES BenchClosedLoop.cpp LIBS lastmile_sim lastmile_viz
                       Boost::program_options)
target_compile_definitions(bench_closed_loop PRIVATE LASTMILE_DYNAMIC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios/dynamic")
# Smoke test only (1 scenario x 2 seeds); the full run is by hand (docs/closed-loop.md).
if(LASTMILE_BUILD_TESTS)
    add_test(NAME benchmark.closed_loop_quick
             COMMAND bench_closed_loop --quick --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/quick)
    set_tests_properties(benchmark.closed_loop_quick PROPERTIES LABELS "benchmark" TIMEOUT 120)
endif()
# Its control: a scenario in which the ego is rammed from behind must make the smoke test fail (the
# message is printed only just before exit status 1).
if(LASTMILE_BUILD_TESTS)
    add_test(NAME benchmark.closed_loop_quick_fails_on_collision
             COMMAND bench_closed_loop --quick --scenario-dir ${CMAKE_CURRENT_SOURCE_DIR}/control --scenarios rammed
                     --jobs 2 --collision-folders --out ${CMAKE_CURRENT_BINARY_DIR}/quick_control)
    set_tests_properties(benchmark.closed_loop_quick_fails_on_collision PROPERTIES LABELS "benchmark" TIMEOUT 120
                         PASS_REGULAR_EXPRESSION "bench_closed_loop: [1-9][0-9]* of [0-9]+ runs collided"
                         FIXTURES_SETUP rammed_runs)
    # ... and --collision-folders kept that run with the scenario that replays it.
    add_test(NAME benchmark.closed_loop_collision_folder
             COMMAND ${CMAKE_COMMAND} -E cat
                     ${CMAKE_CURRENT_BINARY_DIR}/quick_control/collisions/nominal/rammed/seed_1/scenario.json
                     ${CMAKE_CURRENT_BINARY_DIR}/quick_control/collisions/nominal/rammed/seed_1/metrics.json)
    set_tests_properties(benchmark.closed_loop_collision_folder PROPERTIES LABELS "benchmark" TIMEOUT 30
                         FIXTURES_REQUIRED rammed_runs PASS_REGULAR_EXPRESSION "\"collided\": true")
endif()
# The generated-traffic path: one generated scenario (seed 1, a junction) gets its own summary row,
# whatever the run's outcome (the campaign itself is by hand: docs/closed-loop.md).
if(LASTMILE_BUILD_TESTS)
    add_test(NAME benchmark.closed_loop_traffic_row
             COMMAND bench_closed_loop --traffic 1 --traffic-only --sets nominal --seeds 1 --jobs 1
                     --out ${CMAKE_CURRENT_BINARY_DIR}/traffic_row)
    set_tests_properties(benchmark.closed_loop_traffic_row PROPERTIES LABELS "benchmark" TIMEOUT 120
                         PASS_REGULAR_EXPRESSION "\\| nominal \\| traffic_junction \\| 1 \\|")
endif()
