# End-to-end check of the OMPL benchmark pipeline in --quick mode (bench_ompl -> .log ->
# ompl_benchmark_statistics -> SQLite -> Fig. 6(b) and table). Only with the benchmarks built
# (the sanitizer build turns them off) and when ompl-demos' script and Debian's python3 exist.
if(LASTMILE_BUILD_BENCHMARKS)
    find_program(LASTMILE_OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
    if(LASTMILE_OMPL_BENCHMARK_STATISTICS)
        add_test(NAME benchmark.ompl_quick_pipeline
                 COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/benchmark_ompl.sh --bench $<TARGET_FILE:bench_ompl>
                         --out ${CMAKE_CURRENT_BINARY_DIR}/ompl_quick --quick --check)
        set_tests_properties(benchmark.ompl_quick_pipeline PROPERTIES LABELS "benchmark" TIMEOUT 300 COST 20)
    else()
        message(STATUS "ompl_benchmark_statistics not found (package ompl-demos): benchmark pipeline test skipped")
    endif()
endif()

# bench_ompl's and bench_path_quality's path metrics and bench_ompl's ImprovingCurveBiRRT (their sources live
# with the benchmarks).
if(LASTMILE_BUILD_BENCHMARKS)
    lastmile_add_gtest(NAME benchmark_tests
                       SOURCES PathMetricsTest.cpp ${PROJECT_SOURCE_DIR}/benchmarks/ompl/PathMetrics.cpp
                               ImprovingCurveBiRRTTest.cpp ${PROJECT_SOURCE_DIR}/benchmarks/ompl/ImprovingCurveBiRRT.cpp
                               QualityMetricsTest.cpp ${PROJECT_SOURCE_DIR}/benchmarks/quality/QualityMetrics.cpp
                       LIBS lastmile::ompl_ext LABELS benchmark)
    target_include_directories(benchmark_tests PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/ompl
                                                       ${PROJECT_SOURCE_DIR}/benchmarks/quality)
endif()
