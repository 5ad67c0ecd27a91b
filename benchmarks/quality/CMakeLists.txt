# Path quality at a fixed budget against OMPL's planners and a per-world reference (plain main with options).
lastmile_add_benchmark(NAME bench_path_quality
    SOURCES BenchPathQuality.cpp QualityMetrics.cpp QualityWorlds.cpp Isolated.cpp ../ompl/PathMetrics.cpp ../ompl/Se2Setup.cpp
            ../planner/LatticeSearch.cpp
    LIBS lastmile::ompl_ext)
target_compile_definitions(bench_path_quality PRIVATE LASTMILE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# Best cost over time (OMPL Benchmark logs with progress properties) for scripts/plot_cost_over_time.py.
lastmile_add_benchmark(NAME bench_cost_over_time SOURCES CostOverTime.cpp QualityWorlds.cpp Isolated.cpp ../ompl/Se2Setup.cpp
    LIBS lastmile::ompl_ext)
