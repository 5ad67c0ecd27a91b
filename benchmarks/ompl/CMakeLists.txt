# OMPL benchmark campaign: ompl::tools::Benchmark logs for Planner Arena.
lastmile_add_benchmark(NAME bench_ompl SOURCES BenchOmpl.cpp PathMetrics.cpp Se2Setup.cpp LIBS lastmile::ompl_ext)
target_compile_definitions(bench_ompl PRIVATE LASTMILE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
