# Curve engine benchmarks: solver against OMPL's Reeds-Shepp and Dubins on the same pairs, evaluation,
# table generation, file size and load.
lastmile_add_benchmark(NAME bench_curves SOURCES CurvesBenchmark.cpp LIBS lastmile::ompl_ext ompl::ompl)
