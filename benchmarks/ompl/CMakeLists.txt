# OMPL benchmark campaign: ompl::tools::Benchmark logs for Planner Arena.
lastmile_add_benchmark(NAME bench_ompl
    SOURCES BenchOmpl.cpp ImprovingCurveBiRRT.cpp PathMetrics.cpp Se2Setup.cpp ../quality/QualityMetrics.cpp
    LIBS lastmile::ompl_ext)
target_include_directories(bench_ompl PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/quality)
target_compile_definitions(bench_ompl PRIVATE LASTMILE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The reversing campaign end to end in --quick mode: logs and the summary table with every planner.
add_test(NAME benchmark.ompl_reversing_quick
         COMMAND bench_ompl --reversing --quick --out ${CMAKE_CURRENT_BINARY_DIR}/reversing_quick)
set_tests_properties(benchmark.ompl_reversing_quick PROPERTIES LABELS "benchmark" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "\\| all \\| CurveBiRRT_reversing \\|.*\\| all \\| CurveBiRRT_reversing_improved \\|.*\\| all \\| RRTConnect_ReedsShepp \\|.*\\| all \\| RRTConnect_ReedsShepp_simplify \\|.*\\| all \\| BITstar_ReedsShepp \\|")
