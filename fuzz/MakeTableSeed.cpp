// Writes a small curve table (default car, 3 curvature levels, 2 azimuths) to the path given: the
// fuzz seed. Small on purpose: every entry goes through the same checks, so more entries cost time
// per input without reaching more code.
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
    grid.radiusCount = 1;
    grid.azimuthCount = 2;
    grid.headingCount = 1;
    grid.curvatureLevelCount = 3;
    lastmile::saveCurveLibrary(lastmile::CurveLibrary::generate(car, grid), argv[1]);
    return 0;
}
