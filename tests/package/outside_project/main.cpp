// Uses one piece of each installed library and checks a closed-form answer, so the test fails
// when headers, libraries or transitive dependencies are not usable from outside.
#include <cmath>
#include <cstdio>

#include <lastmile/core/Footprint.h>

int main()
{
    const lastmile::CircleFootprint car(4.0, 1.8);
    const double expected = std::sqrt((16.0 + 9.0 * 1.8 * 1.8) / 36.0);
    if (car.circleCount() != 3 || std::abs(car.radius() - expected) > 1e-12)
    {
        std::fprintf(stderr, "footprint radius %g, expected %g\n", car.radius(), expected);
        return 1;
    }
    std::printf("outside project linked lastmile: ok\n");
    return 0;
}
