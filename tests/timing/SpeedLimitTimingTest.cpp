// Speed limits of path stretches (PathNode::speedLimit): the timed motion keeps every stretch's
// limit at every sampled instant (read from the trajectory rows, not from the library's checks),
// drives near it there (the closed-form time length / limit), is faster elsewhere, and a limit at or
// above the vehicle's changes nothing. Bad limits are clear errors.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "TimingTestSupport.h"
#include "lastmile/timing/TimingPlanner.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    /** The time at which the trajectory first reaches arc length \e s (linear between rows). */
    double timeAt(const Trajectory &rows, double s)
    {
        for (std::size_t k = 1; k < rows.size(); ++k)
            if (rows[k].s >= s)
            {
                const double ds = rows[k].s - rows[k - 1].s;
                const double f = ds > 0.0 ? (s - rows[k - 1].s) / ds : 1.0;
                return rows[k - 1].t + f * (rows[k].t - rows[k - 1].t);
            }
        return rows.back().t;
    }

    /** Nodes [first, last) of \e path get speed limit \e limit (the stretch from s_first to s_last). */
    void limitStretch(GeometricPath &path, std::size_t first, std::size_t last, double limit)
    {
        for (std::size_t i = first; i < last; ++i)
            path[i].speedLimit = limit;
    }
} // namespace

TEST(SpeedLimitedStretch, IsKeptThereAndDrivenNearItsLimitWhileTheRestIsFaster)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    for (unsigned seed = 0; seed < 20; ++seed)
    {
        std::mt19937 rng(500 + seed);
        GeometricPath path = randomPath(rng, 40);
        // The limited stretch starts at least 8 m in (room to speed up before it) and is 8-12 nodes long.
        std::uniform_int_distribution<std::size_t> firstNode(8, 20), length(8, 12);
        const std::size_t first = firstNode(rng), last = std::min(first + length(rng), path.size() - 2);
        const double limit = std::uniform_real_distribution<double>(0.6, 1.5)(rng);
        limitStretch(path, first, last, limit);
        StartMotion start;
        start.speed = std::uniform_real_distribution<double>(0.0, car.maxSpeed)(rng);
        const std::string label = "seed " + std::to_string(seed);

        const TimingResult res = planner.plan(path, start, {});
        ASSERT_EQ(res.status, TimingStatus::Optimal) << label << ": " << res.message;
        const double s0 = path[first].s, s1 = path[last].s;
        double fastestOutside = 0.0;
        for (const TrajectorySample &row : res.trajectory)
        {
            ASSERT_LE(row.v, car.maxSpeed + 1e-9) << label;
            if (row.s >= s0 && row.s <= s1)
                ASSERT_LE(row.v, limit + 1e-9) << label << " at s = " << row.s;
            else
                fastestOutside = std::max(fastestOutside, row.v);
        }
        EXPECT_GT(fastestOutside, limit + 1.0) << label; // the limit is the stretch's only
        const double through = timeAt(res.trajectory, s1) - timeAt(res.trajectory, s0);
        EXPECT_GE(through, (s1 - s0) / limit * (1.0 - 1e-6)) << label;
        EXPECT_LE(through, (s1 - s0) / limit * 1.15) << label; // near the limit, not crawling
    }
}

TEST(SpeedLimitedStretch, ALimitAtOrAboveTheVehiclesChangesNothing)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    for (unsigned seed = 0; seed < 10; ++seed)
    {
        std::mt19937 rng(600 + seed);
        const GeometricPath path = randomPath(rng, 30);
        const ObstacleList obstacles = randomCrossings(rng, path, 2);
        GeometricPath limited = path;
        limitStretch(limited, 0, limited.size() - 1, seed % 2 ? car.maxSpeed : 10.0);
        const TimingResult a = planner.plan(path, {}, obstacles), b = planner.plan(limited, {}, obstacles);
        ASSERT_EQ(a.status, b.status) << seed;
        EXPECT_EQ(a.timestamps, b.timestamps) << seed;
    }
}

TEST(SpeedLimitedStretch, BadLimitsAreClearErrors)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()})
    {
        GeometricPath path = straightPath(10, 1.0);
        path[4].speedLimit = bad;
        const TimingResult res = planner.plan(path, {}, {});
        EXPECT_EQ(res.status, TimingStatus::InvalidInput) << bad;
        EXPECT_NE(res.message.find("node 4: speed limit must be positive"), std::string::npos) << res.message;
    }
    GeometricPath path = straightPath(10, 1.0);
    limitStretch(path, 0, 3, 1.0);
    StartMotion start;
    start.speed = 2.0;
    const TimingResult res = planner.plan(path, start, {});
    EXPECT_EQ(res.status, TimingStatus::InvalidInput);
    EXPECT_NE(res.message.find("first segment's speed limit"), std::string::npos) << res.message;
}
