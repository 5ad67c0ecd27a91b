// A timing-only user's program: it times a straight 20 m path from rest to rest with the timing
// library alone and checks the closed-form minimum time (accelerate at amax to vmax, cruise, brake).
#include <cmath>
#include <cstdio>

#include <lastmile/core/PathNode.h>
#include <lastmile/core/VehicleParams.h>
#include <lastmile/timing/TimingPlanner.h>

int main()
{
    lastmile::VehicleParams car;
    car.maxSpeed = 2.0;
    car.maxAccel = 1.0;
    lastmile::GeometricPath path;
    for (int i = 0; i <= 20; ++i)
    {
        lastmile::PathNode node;
        node.pose = {static_cast<double>(i), 0.0, 0.0};
        node.s = i;
        path.push_back(node);
    }
    const lastmile::timing::TimingResult timed = lastmile::timing::TimingPlanner(car).plan(path, {}, {});
    // 2 s to reach 2 m/s over 2 m, 16 m at 2 m/s, 2 s to stop: 12 s.
    const double expected =
        2.0 * car.maxSpeed / car.maxAccel + (20.0 - car.maxSpeed * car.maxSpeed / car.maxAccel) / car.maxSpeed;
    if (!timed.ok() || std::abs(timed.minimumTime - expected) > 1e-6 ||
        !(timed.timestamps.back() >= expected - 1e-9 && timed.timestamps.back() <= 1.02 * expected))
    {
        std::fprintf(stderr, "timing: %s, minimum %g s (expected %g), arrival %g s\n", timed.message.c_str(),
                     timed.minimumTime, expected, timed.timestamps.empty() ? -1.0 : timed.timestamps.back());
        return 1;
    }
    std::printf("timing-only project: 20 m timed %.3f s (minimum %.3f s): ok\n", timed.timestamps.back(),
                timed.minimumTime);
    return 0;
}
