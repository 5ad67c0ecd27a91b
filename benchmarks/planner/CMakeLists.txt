# Planner quality and speed on the paper's disk worlds (the success rate within 1 s).
lastmile_add_benchmark(NAME bench_planner SOURCES PlannerBenchmark.cpp LIBS lastmile::ompl_ext)
# Resolution-complete feasibility search (state lattice over the table curves) on the disk worlds.
lastmile_add_benchmark(NAME lattice_feasibility SOURCES LatticeFeasibility.cpp LatticeSearch.cpp LIBS lastmile::ompl_ext)
