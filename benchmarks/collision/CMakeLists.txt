lastmile_add_benchmark(NAME bench_collision SOURCES BenchCollision.cpp LIBS lastmile::ompl_ext)
