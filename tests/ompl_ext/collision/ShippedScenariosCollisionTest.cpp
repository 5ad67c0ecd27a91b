#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"

using namespace lastmile;

namespace
{
    Scenario shipped(const std::string &name)
    {
        return loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/" + name + ".json");
    }
} // namespace

class ShippedScenario : public ::testing::TestWithParam<const char *>
{
};

TEST_P(ShippedScenario, BuildsAndKeepsStartAndGoalFree)
{
    const Scenario s = shipped(GetParam());
    const CollisionWorld world(s);
    EXPECT_GT(world.pieceCount(), 0u);
    for (const Pose2 &pose : {s.start.pose, s.goal.pose})
    {
        // The circles are conservative, so valid circles need a free exact rectangle, never the reverse.
        EXPECT_TRUE(world.isValid(pose)) << GetParam() << " at " << pose.x << ", " << pose.y;
        EXPECT_GT(world.clearance(pose), 0.0);
        EXPECT_FALSE(rectangleHitsStaticObstacle(pose, s));
    }
}

INSTANTIATE_TEST_SUITE_P(All, ShippedScenario,
                         ::testing::Values("disk_world", "corridor_90", "parking_lot", "grid_map"));

namespace
{
    /** A straight (radius 0) or a circular arc of signed radius. */
    struct Piece
    {
        double length;
        double radius;
    };

    /** The same hand-built drivable paths as tests/core/ShippedScenariosTest.cpp (turning radius 4 m). */
    std::vector<Piece> witness(const std::string &name)
    {
        if (name == "corridor_90")
            return {{13.0, 0.0}, {2 * M_PI, 4.0}, {14.0, 0.0}};
        if (name == "parking_lot")
            return {{22.25, 0.0}, {2 * M_PI, 4.0}, {2.0, 0.0}};
        return {{16.5, 0.0}, {2 * M_PI, 4.0}, {16.5, 0.0}};
    }
} // namespace

class ShippedWitness : public ::testing::TestWithParam<const char *>
{
};

TEST_P(ShippedWitness, DrivablePathPassesTheMotionCheck)
{
    const Scenario s = shipped(GetParam());
    const CollisionWorld world(s);
    Pose2 base = s.start.pose;
    double minClearance = std::numeric_limits<double>::infinity();
    for (const Piece &piece : witness(GetParam()))
    {
        const double k = piece.radius == 0.0 ? 0.0 : 1.0 / piece.radius;
        auto poseAt = [&](double t)
        {
            return k == 0.0 ? compose(base, {t, 0.0, 0.0})
                            : compose(base, {std::sin(k * t) / k, (1.0 - std::cos(k * t)) / k, k * t});
        };
        for (double t = 0.0; t <= piece.length; t += 0.05)
            minClearance = std::min(minClearance, world.clearance(poseAt(t)));
        EXPECT_TRUE(world.isMotionValid(poseAt, piece.length, std::abs(k)))
            << GetParam() << ": piece of length " << piece.length << " rejected";
        base = poseAt(piece.length);
    }
    RecordProperty("min_circle_clearance", std::to_string(minClearance));
    EXPECT_GT(minClearance, CollisionWorld::DEFAULT_MOTION_MARGIN);
}

INSTANTIATE_TEST_SUITE_P(All, ShippedWitness, ::testing::Values("corridor_90", "parking_lot", "grid_map"));
