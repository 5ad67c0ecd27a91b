# Timing benchmarks; NLopt (SLSQP) is a benchmark-only dependency for the side-by-side comparison.
find_package(NLopt QUIET)
lastmile_add_benchmark(NAME bench_timing SOURCES TimingBenchmark.cpp LIBS lastmile::timing)
target_include_directories(bench_timing PRIVATE ${PROJECT_SOURCE_DIR}/tests/timing)
if(NLopt_FOUND)
    target_link_libraries(bench_timing PRIVATE NLopt::nlopt)
    target_compile_definitions(bench_timing PRIVATE LASTMILE_HAVE_NLOPT=1)
endif()
