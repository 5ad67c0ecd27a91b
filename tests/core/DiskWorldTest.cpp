#include <cmath>

#include <gtest/gtest.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/Geometry2D.h"

using namespace lastmile;

namespace
{
    const std::vector<DiskObstacle> disksOf(const Scenario &s)
    {
        std::vector<DiskObstacle> d;
        for (const StaticObstacle &o : s.staticObstacles)
            d.push_back(std::get<DiskObstacle>(o));
        return d;
    }
} // namespace

TEST(DiskWorld, SameSeedAndHeadingSameWorld)
{
    for (std::uint64_t seed = 0; seed < 50; ++seed)
    {
        const auto a = disksOf(makeDiskWorld(seed, 0.3)), b = disksOf(makeDiskWorld(seed, 0.3));
        ASSERT_EQ(a.size(), 15u);
        for (std::size_t i = 0; i < a.size(); ++i)
        {
            ASSERT_EQ(a[i].centre, b[i].centre);
            ASSERT_EQ(a[i].radius, b[i].radius);
        }
        const auto other = disksOf(makeDiskWorld(seed + 1000));
        ASSERT_NE(a[0].centre, other[0].centre);
    }
}

TEST(DiskWorld, KnownValuesPinThePortableGenerator)
{
    // mt19937_64's output is fixed by the standard; the 53-bit mapping is ours: the same on every platform.
    const auto d = disksOf(makeDiskWorld(1));
    EXPECT_DOUBLE_EQ(d[0].centre.x(), 0.4204845683345404);
    EXPECT_DOUBLE_EQ(d[0].centre.y(), 7.017962275658389);
    EXPECT_DOUBLE_EQ(d[0].radius, 1.8670370718667653);
}

TEST(DiskWorld, LayoutAndClearanceOverManySeeds)
{
    double radiusSum = 0.0;
    int n = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed)
    {
        for (double heading : {0.0, M_PI / 4, M_PI / 2, -M_PI / 4})
        {
            const Scenario s = makeDiskWorld(seed, heading);
            ASSERT_EQ(s.staticObstacles.size(), static_cast<std::size_t>(DiskWorld::DISK_COUNT));
            EXPECT_DOUBLE_EQ(s.start.pose.theta, heading);
            EXPECT_EQ(s.goal.pose.x, 20.0);
            EXPECT_EQ(s.goal.pose.y, 20.0);
            EXPECT_DOUBLE_EQ(s.goal.pose.theta, M_PI / 4);
            EXPECT_EQ(s.vehicle.maxCurvatureRate, 0.15);
            const RectangleCorners start = orientedRectangle(s.start.pose, s.vehicle.length, s.vehicle.width);
            const RectangleCorners goal = orientedRectangle(s.goal.pose, s.vehicle.length, s.vehicle.width);
            ASSERT_TRUE(rectangleInsideBounds(start, s.bounds));
            ASSERT_TRUE(rectangleInsideBounds(goal, s.bounds));
            // The margin holds against the exact rectangle at any start heading.
            ASSERT_GE(rectangleStaticClearance(start, s), DiskWorld::CLEARANCE_MARGIN);
            ASSERT_GE(rectangleStaticClearance(goal, s), DiskWorld::CLEARANCE_MARGIN);
            // The lead lanes: the car slid LEAD_LENGTH along its heading out of the start, and into the
            // goal, keeps the margin (the lane is the union of those rectangles).
            for (double t = 0.0; t <= DiskWorld::LEAD_LENGTH; t += 0.05)
            {
                const Pose2 out{s.start.pose.x + t * std::cos(heading), s.start.pose.y + t * std::sin(heading),
                                heading};
                const Pose2 in{s.goal.pose.x - t * std::cos(M_PI / 4), s.goal.pose.y - t * std::sin(M_PI / 4),
                               M_PI / 4};
                for (const Pose2 &p : {out, in})
                {
                    const RectangleCorners lane = orientedRectangle(p, 1e-3, s.vehicle.width);
                    ASSERT_GE(rectangleStaticClearance(lane, s), DiskWorld::CLEARANCE_MARGIN - 1e-9)
                        << "seed " << seed << " lane at " << t;
                }
            }
            if (heading != 0.0)
                continue;
            for (const DiskObstacle &d : disksOf(s))
            {
                ASSERT_GE(d.radius, DiskWorld::MIN_RADIUS);
                ASSERT_LE(d.radius, DiskWorld::MAX_RADIUS);
                ASSERT_GE(d.centre.x(), DiskWorld::CENTRE_MIN);
                ASSERT_LE(d.centre.x(), DiskWorld::CENTRE_MAX);
                ASSERT_GE(d.centre.y(), DiskWorld::CENTRE_MIN);
                ASSERT_LE(d.centre.y(), DiskWorld::CENTRE_MAX);
                radiusSum += d.radius;
                ++n;
            }
        }
    }
    // Uniform radii in [0.5, 2]: mean 1.25 (3000 draws, standard error ~0.008).
    EXPECT_NEAR(radiusSum / n, 1.25, 0.04);
}
