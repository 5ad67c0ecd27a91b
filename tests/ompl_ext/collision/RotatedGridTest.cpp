// An occupancy grid turned by its origin's yaw (ROS map YAML origin [x, y, yaw]) reaches the
// collision world turned: every world point is judged by the cell it lies in.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

using namespace lastmile;

namespace
{
    OccupancyGridObstacle randomGrid(std::mt19937 &rng, double yaw)
    {
        OccupancyGridObstacle g;
        g.origin = Eigen::Vector2d(3.0, -2.0);
        g.yaw = yaw;
        g.resolution = 0.25;
        g.cols = 12;
        g.rows = 9;
        std::bernoulli_distribution occupied(0.4);
        for (int i = 0; i < g.cols * g.rows; ++i)
            g.occupied.push_back(occupied(rng) ? 1 : 0);
        return g;
    }

    /**
     * Counts the sample points where the world's verdict on a 1e-9 m circle differs from the cell of
     * \e truth that holds the point. The cell is found by turning the point back by truth.yaw about
     * the origin and dividing by the resolution (points within 1e-6 of a cell edge are skipped).
     */
    int disagreements(const CollisionWorld &world, const OccupancyGridObstacle &truth, int samples)
    {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> x(-2.0, 8.0), y(-4.0, 6.0);
        const double c = std::cos(truth.yaw), s = std::sin(truth.yaw);
        int wrong = 0;
        for (int i = 0; i < samples; ++i)
        {
            const Eigen::Vector2d p(x(rng), y(rng));
            const Eigen::Vector2d d = p - truth.origin;
            const double u = (c * d.x() + s * d.y()) / truth.resolution,
                         v = (-s * d.x() + c * d.y()) / truth.resolution;
            const double du = u - std::round(u), dv = v - std::round(v);
            if (std::abs(du) < 1e-6 || std::abs(dv) < 1e-6)
                continue;
            const bool occupied = truth.isOccupied(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)));
            if (world.isCircleFree({p, 1e-9}) == occupied)
                ++wrong;
        }
        return wrong;
    }
} // namespace

TEST(RotatedGrid, EveryPointIsJudgedByTheTurnedCellItLiesIn)
{
    std::mt19937 rng(11);
    const CircleFootprint car(0.6, 0.5);
    for (double yaw : {0.0, 0.7, 1.5707963267948966, -2.5})
    {
        const OccupancyGridObstacle g = randomGrid(rng, yaw);
        const CollisionWorld world({-10, -10, 20, 20}, {g}, car);
        EXPECT_EQ(disagreements(world, g, 20000), 0) << "yaw " << yaw;
        if (yaw != 0.0)
        {
            // Control: a world built from the same cells without the turn is judged wrong at many points.
            OccupancyGridObstacle unturned = g;
            unturned.yaw = 0.0;
            const CollisionWorld flat({-10, -10, 20, 20}, {unturned}, car);
            EXPECT_GT(disagreements(flat, g, 20000), 300) << "yaw " << yaw;
        }
    }
}
