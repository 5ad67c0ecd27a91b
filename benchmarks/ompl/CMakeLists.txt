# OMPL benchmark campaign: ompl::tools::Benchmark logs for Planner Arena.
lastmile_add_benchmark(NAME bench_ompl SOURCES BenchOmpl.cpp PathMetrics.cpp Se2Setup.cpp ../quality/QualityMetrics.cpp
    LIBS lastmile::ompl_ext)
target_include_directories(bench_ompl PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/quality)
target_compile_definitions(bench_ompl PRIVATE LASTMILE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
