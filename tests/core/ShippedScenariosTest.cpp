#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"

using namespace lastmile;

namespace
{
    std::string scenarioDir()
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios";
    }

    /** A witness path piece: a straight (radius 0) or a circular arc of signed radius. */
    struct Piece
    {
        double length;
        double radius; ///< 0 for a straight, > 0 turns left, < 0 turns right
    };

    /** Poses every \e step metres along the pieces, from \e start (closed-form integration). */
    std::vector<Pose2> drive(const Pose2 &start, const std::vector<Piece> &pieces, double step)
    {
        std::vector<Pose2> out{start};
        Pose2 p = start;
        for (const Piece &piece : pieces)
        {
            const int n = std::max(1, static_cast<int>(std::ceil(piece.length / step)));
            const Pose2 base = p;
            for (int i = 1; i <= n; ++i)
            {
                const double s = piece.length * i / n;
                if (piece.radius == 0.0)
                    p = compose(base, {s, 0.0, 0.0});
                else
                {
                    const double k = 1.0 / piece.radius;
                    p = compose(base, {std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s});
                }
                out.push_back(p);
            }
        }
        return out;
    }

    /**
     * Hand-built paths with turning radius >= 4 m (the default vehicle's minimum) from start to
     * goal: proof that each shipped world is drivable and leaves room.
     */
    const std::map<std::string, std::vector<Piece>> &witnesses()
    {
        static const std::map<std::string, std::vector<Piece>> w{
            {"corridor_90", {{13.0, 0.0}, {2 * M_PI, 4.0}, {14.0, 0.0}}},
            {"parking_lot", {{22.25, 0.0}, {2 * M_PI, 4.0}, {2.0, 0.0}}},
            {"grid_map", {{16.5, 0.0}, {2 * M_PI, 4.0}, {16.5, 0.0}}},
        };
        return w;
    }

    /** Rectangle clearance that keeps the paper's 3 covering circles clear too (they reach <= 0.455 m out). */
    constexpr double MIN_WITNESS_CLEARANCE = 0.5;
} // namespace

TEST(ShippedScenarios, EveryScenarioFileLoadsWithStartAndGoalClear)
{
    int count = 0;
    for (const auto &entry : std::filesystem::directory_iterator(scenarioDir()))
    {
        if (entry.path().extension() != ".json")
            continue;
        ++count;
        SCOPED_TRACE(entry.path().string());
        Scenario s;
        ASSERT_NO_THROW(s = loadScenario(entry.path().string()));
        EXPECT_EQ(s.name, entry.path().stem().string());
        const VehicleParams &v = s.vehicle;
        for (const Pose2 &pose : {s.start.pose, s.goal.pose})
        {
            const RectangleCorners r = orientedRectangle(pose, v.length, v.width);
            EXPECT_TRUE(rectangleInsideBounds(r, s.bounds));
            EXPECT_GE(rectangleStaticClearance(r, s), MIN_WITNESS_CLEARANCE);
        }
    }
    EXPECT_GE(count, 4);
}

TEST(ShippedScenarios, DefaultVehicleEverywhere)
{
    for (const char *name : {"disk_world", "corridor_90", "parking_lot", "grid_map"})
    {
        const Scenario s = loadScenario(scenarioDir() + "/" + name + ".json");
        EXPECT_EQ(s.vehicle.length, 4.0) << name;
        EXPECT_EQ(s.vehicle.width, 1.8) << name;
        EXPECT_EQ(s.vehicle.maxCurvature, 0.25) << name;
        EXPECT_EQ(s.vehicle.maxCurvatureRate, 0.15) << name;
        EXPECT_EQ(s.vehicle.maxSpeed, 3.0) << name;
        EXPECT_EQ(s.vehicle.maxAccel, 1.0) << name;
    }
}

TEST(ShippedScenarios, WorldsAreDrivableWithTheMinimumTurningRadius)
{
    for (const auto &[name, pieces] : witnesses())
    {
        SCOPED_TRACE(name);
        const Scenario s = loadScenario(scenarioDir() + "/" + name + ".json");
        for (const Piece &p : pieces)
            ASSERT_TRUE(p.radius == 0.0 || std::abs(p.radius) >= 1.0 / s.vehicle.maxCurvature);
        const std::vector<Pose2> poses = drive(s.start.pose, pieces, 0.02);
        double minClearance = INFINITY;
        for (const Pose2 &pose : poses)
        {
            const RectangleCorners r = orientedRectangle(pose, s.vehicle.length, s.vehicle.width);
            ASSERT_TRUE(rectangleInsideBounds(r, s.bounds)) << pose.x << ", " << pose.y;
            minClearance = std::min(minClearance, rectangleStaticClearance(r, s, 10.0));
        }
        EXPECT_GE(minClearance, MIN_WITNESS_CLEARANCE);
        const Pose2 &end = poses.back();
        EXPECT_LT(std::hypot(end.x - s.goal.pose.x, end.y - s.goal.pose.y), 1e-6);
        EXPECT_LT(std::abs(angleDifference(end.theta, s.goal.pose.theta)), 1e-6);
        RecordProperty("min_clearance_" + name, std::to_string(minClearance));
    }
}

TEST(ShippedScenarios, DiskWorldFileIsMakeDiskWorldSeedOne)
{
    const Scenario file = loadScenario(scenarioDir() + "/disk_world.json");
    const Scenario made = makeDiskWorld(1);
    ASSERT_EQ(file.staticObstacles.size(), made.staticObstacles.size());
    for (std::size_t i = 0; i < made.staticObstacles.size(); ++i)
    {
        const auto &a = std::get<DiskObstacle>(file.staticObstacles[i]);
        const auto &b = std::get<DiskObstacle>(made.staticObstacles[i]);
        EXPECT_EQ(a.centre, b.centre); // written in shortest round-trip form: bit-exact
        EXPECT_EQ(a.radius, b.radius);
    }
    EXPECT_EQ(file.bounds.xmin, made.bounds.xmin);
    EXPECT_EQ(file.bounds.ymax, made.bounds.ymax);
    EXPECT_EQ(file.goal.pose.theta, made.goal.pose.theta);
    EXPECT_EQ(file.start.pose.x, made.start.pose.x);
}
