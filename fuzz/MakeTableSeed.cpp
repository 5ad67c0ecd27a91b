// Writes a small curve table (default car, a 3-level grid) to the path given: the fuzz seed.
#include <cstdio>

#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

int main(int argc, char **argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: fuzz_make_table_seed OUTPUT\n");
        return 2;
    }
    lastmile::VehicleParams car;
    car.maxCurvatureRate = 0.15;
    lastmile::CurveLibraryConfig grid = lastmile::CurveLibraryConfig::defaultsFor(car);
    grid.radiusCount = 2;
    grid.azimuthCount = 3;
    grid.headingCount = 2;
    grid.curvatureLevelCount = 3;
    lastmile::saveCurveLibrary(lastmile::CurveLibrary::generate(car, grid), argv[1]);
    return 0;
}
