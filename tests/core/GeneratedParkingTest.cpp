#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/GeneratedParking.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"

using namespace lastmile;

namespace
{
    constexpr std::uint64_t SEEDS = 300;

    std::vector<std::vector<Eigen::Vector2d>> polygonsOf(const Scenario &s)
    {
        std::vector<std::vector<Eigen::Vector2d>> out;
        for (const StaticObstacle &o : s.staticObstacles)
            out.push_back(std::get<PolygonObstacle>(o).vertices);
        return out;
    }

    /** The smallest distance from the vehicle's covering circles at \e pose to any obstacle polygon. */
    double circleClearance(const Scenario &s, const Pose2 &pose)
    {
        const CircleFootprint footprint(s.vehicle.length, s.vehicle.width);
        double d = std::numeric_limits<double>::infinity();
        for (const std::vector<Eigen::Vector2d> &ring : polygonsOf(s))
            for (const Circle &c : footprint.circlesAt(pose))
                d = std::min(d, polygonDiskDistance(ring, c.centre, c.radius));
        return d;
    }

    /** The exact rectangle is inside the bounds and the covering circles keep MIN_CLEARANCE. */
    bool footprintFree(const Scenario &s, const Pose2 &pose)
    {
        return rectangleInsideBounds(orientedRectangle(pose, s.vehicle.length, s.vehicle.width), s.bounds) &&
               circleClearance(s, pose) >= GeneratedParking::MIN_CLEARANCE - 1e-12;
    }

    double minX(const std::vector<Eigen::Vector2d> &ring)
    {
        double x = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d &v : ring)
            x = std::min(x, v.x());
        return x;
    }

    double maxX(const std::vector<Eigen::Vector2d> &ring)
    {
        double x = -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d &v : ring)
            x = std::max(x, v.x());
        return x;
    }

    /** The nearest polygon's x wholly behind the goal (its front) and wholly ahead of it (its rear). */
    struct Gap
    {
        double behind{0.0};
        double ahead{0.0};
        double length() const { return ahead - behind; }
    };

    Gap gapAroundGoal(const Scenario &s)
    {
        double ahead = std::numeric_limits<double>::infinity(), behind = -std::numeric_limits<double>::infinity();
        for (const std::vector<Eigen::Vector2d> &ring : polygonsOf(s))
        {
            if (minX(ring) > s.goal.pose.x)
                ahead = std::min(ahead, minX(ring));
            if (maxX(ring) < s.goal.pose.x)
                behind = std::max(behind, maxX(ring));
        }
        return {behind, ahead};
    }

    std::vector<Scenario> worldsOfKind(ParkingKind kind)
    {
        std::vector<Scenario> out;
        for (std::uint64_t seed = 1; seed <= SEEDS; ++seed)
            if (parkingKindOf(seed) == kind)
                out.push_back(makeParkingWorld(seed));
        return out;
    }
} // namespace

TEST(GeneratedParking, KindIsSeedModThreeAndNamesSayIt)
{
    EXPECT_EQ(parkingKindOf(3), ParkingKind::ReverseBay);
    EXPECT_EQ(parkingKindOf(4), ParkingKind::ParallelGap);
    EXPECT_EQ(parkingKindOf(5), ParkingKind::DeadEnd);
    for (std::uint64_t seed = 1; seed <= 30; ++seed)
        EXPECT_EQ(makeParkingWorld(seed).name,
                  std::string(toString(static_cast<ParkingKind>(seed % 3))) + "_" + std::to_string(seed));
}

TEST(GeneratedParking, SameSeedSameWorldOtherSeedOtherWorld)
{
    for (std::uint64_t seed = 1; seed <= 60; ++seed)
    {
        const Scenario a = makeParkingWorld(seed), b = makeParkingWorld(seed);
        ASSERT_EQ(polygonsOf(a), polygonsOf(b)) << a.name;
        EXPECT_EQ(a.start.pose.x, b.start.pose.x);
        EXPECT_EQ(a.goal.pose.x, b.goal.pose.x);
        EXPECT_EQ(a.bounds.xmax, b.bounds.xmax);
        // The same kind three seeds on: another world.
        EXPECT_NE(polygonsOf(a), polygonsOf(makeParkingWorld(seed + 3))) << a.name;
    }
}

TEST(GeneratedParking, StartAndGoalAreFreeForTheCoveringCirclesAndInsideTheBounds)
{
    for (std::uint64_t seed = 1; seed <= SEEDS; ++seed)
    {
        const Scenario s = makeParkingWorld(seed);
        ASSERT_FALSE(s.staticObstacles.empty()) << s.name;
        EXPECT_TRUE(footprintFree(s, s.start.pose)) << s.name << " start";
        EXPECT_TRUE(footprintFree(s, s.goal.pose)) << s.name << " goal";
        EXPECT_GT(std::hypot(s.goal.pose.x - s.start.pose.x, s.goal.pose.y - s.start.pose.y), 3.0) << s.name;
    }
    // Control: the check rejects a goal moved onto a parked car, and one pushed out of the bounds.
    Scenario s = makeParallelGapWorld(1);
    const Eigen::Vector2d corner = polygonsOf(s).front().front();
    EXPECT_FALSE(footprintFree(s, {corner.x(), corner.y(), 0.0}));
    EXPECT_FALSE(footprintFree(s, {s.goal.pose.x, s.bounds.ymin + 0.5, 0.0}));
}

TEST(GeneratedParking, VehicleIsTheShippedReversingScenariosOne)
{
    const std::string dir = std::string(LASTMILE_SOURCE_DIR) + "/scenarios/";
    for (const char *name : {"three_point_turn", "reverse_bay_parking", "parallel_parking"})
    {
        const VehicleParams shipped = loadScenario(dir + name + ".json").vehicle;
        for (std::uint64_t seed = 1; seed <= 3; ++seed)
        {
            const VehicleParams v = makeParkingWorld(seed).vehicle;
            EXPECT_EQ(v.length, shipped.length) << name;
            EXPECT_EQ(v.width, shipped.width) << name;
            EXPECT_EQ(v.maxCurvature, shipped.maxCurvature) << name;
            EXPECT_EQ(v.maxCurvatureRate, shipped.maxCurvatureRate) << name;
            EXPECT_EQ(v.maxSpeed, shipped.maxSpeed) << name;
            EXPECT_EQ(v.maxAccel, shipped.maxAccel) << name;
            EXPECT_EQ(v.maxReverseSpeed, shipped.maxReverseSpeed) << name;
            EXPECT_EQ(v.maxReverseSpeed, 1.5);
        }
    }
}

TEST(GeneratedParking, PolygonsAreSimpleCounterClockwiseDisjointAndInsideTheBounds)
{
    for (std::uint64_t seed = 1; seed <= SEEDS; ++seed)
    {
        const Scenario s = makeParkingWorld(seed);
        const auto rings = polygonsOf(s);
        for (std::size_t i = 0; i < rings.size(); ++i)
        {
            EXPECT_TRUE(isSimplePolygon(rings[i])) << s.name;
            EXPECT_GT(polygonSignedArea2(rings[i]), 0.0) << s.name;
            EXPECT_TRUE(polygonInsideBounds(rings[i], s.bounds)) << s.name;
            for (std::size_t j = i + 1; j < rings.size(); ++j)
                EXPECT_FALSE(polygonsIntersect(rings[i], rings[j])) << s.name << " obstacles " << i << ", " << j;
        }
    }
}

// The gap is measured in lengths of the three covering circles, closed form: centres at +-l/3, radius
// sqrt((l^2 + 9 w^2) / 36), so the circles reach l/3 + radius either side of the centre.
TEST(GeneratedParking, ParallelGapIsOneAndAHalfToTwoCoveredLengthsWithTheGoalInItsMiddle)
{
    double shortest = std::numeric_limits<double>::infinity(), longest = 0.0;
    for (const Scenario &s : worldsOfKind(ParkingKind::ParallelGap))
    {
        const double l = s.vehicle.length, w = s.vehicle.width;
        const double coveredLength = 2.0 * (l / 3.0 + std::sqrt((l * l + 9.0 * w * w) / 36.0));
        const Gap g = gapAroundGoal(s);
        const double gap = g.length() / coveredLength;
        EXPECT_NEAR(s.goal.pose.x, 0.5 * (g.behind + g.ahead), 1e-9) << s.name;
        EXPECT_GE(gap, ParallelGapWorld::MIN_GAP_LENGTHS - 1e-9) << s.name;
        EXPECT_LE(gap, ParallelGapWorld::MAX_GAP_LENGTHS + 1e-9) << s.name;
        shortest = std::min(shortest, gap);
        longest = std::max(longest, gap);
        EXPECT_EQ(s.goal.pose.theta, 0.0) << s.name;
        EXPECT_LT(s.goal.pose.y, s.start.pose.y) << s.name << ": the goal is at the kerb";
    }
    // The gaps spread over the range (100 draws from it).
    EXPECT_LT(shortest, 1.55);
    EXPECT_GT(longest, 1.95);
    // Control: the oracle measures a gap it is given.
    Scenario control;
    control.goal.pose = {10.0, 1.0, 0.0};
    control.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>,
                                         PolygonObstacle{{{2.0, 0.0}, {7.0, 0.0}, {7.0, 2.0}, {2.0, 2.0}}});
    control.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>,
                                         PolygonObstacle{{{13.5, 0.0}, {18.0, 0.0}, {18.0, 2.0}, {13.5, 2.0}}});
    EXPECT_DOUBLE_EQ(gapAroundGoal(control).length(), 6.5);
}

TEST(GeneratedParking, BayGoalFacesOutWithTheBoundsBehindIt)
{
    for (const Scenario &s : worldsOfKind(ParkingKind::ReverseBay))
    {
        EXPECT_DOUBLE_EQ(s.goal.pose.theta, -M_PI / 2.0) << s.name;
        EXPECT_LT(s.start.pose.y, s.goal.pose.y) << s.name << ": facing out is facing the aisle";
        // No forward way in: a car 1 m behind the goal pose would stick out of the bounds.
        const Pose2 behind{s.goal.pose.x, s.goal.pose.y + 1.0, s.goal.pose.theta};
        EXPECT_FALSE(rectangleInsideBounds(orientedRectangle(behind, s.vehicle.length, s.vehicle.width), s.bounds))
            << s.name;
        // The goal bay is empty: no parked car's centre within a bay width of the goal's x in the row.
        for (const std::vector<Eigen::Vector2d> &ring : polygonsOf(s))
            EXPECT_GT(std::abs(0.5 * (minX(ring) + maxX(ring)) - s.goal.pose.x), ReverseBayWorld::MIN_BAY_WIDTH - 0.2)
                << s.name;
    }
}

TEST(GeneratedParking, DeadEndIsTooNarrowForAForwardUTurnAndEndsInAWall)
{
    int parkedCars = 0;
    for (const Scenario &s : worldsOfKind(ParkingKind::DeadEnd))
    {
        const double width = s.bounds.ymax - s.bounds.ymin;
        EXPECT_GE(width, 7.0) << s.name;
        EXPECT_LE(width, 9.0) << s.name;
        // A forward U-turn at full lock sweeps 2 / kmax plus the covering circles' width.
        const double radius = CircleFootprint(s.vehicle.length, s.vehicle.width).radius();
        EXPECT_LT(width, 2.0 / s.vehicle.maxCurvature + 2.0 * radius) << s.name;
        EXPECT_EQ(s.start.pose.theta, 0.0) << s.name << ": arrives facing the wall";
        EXPECT_DOUBLE_EQ(s.goal.pose.theta, M_PI) << s.name << ": leaves facing out";
        const auto rings = polygonsOf(s);
        const bool wallAtTheEnd = std::any_of(rings.begin(), rings.end(),
                                              [&](const std::vector<Eigen::Vector2d> &r)
                                              {
                                                  return polygonIntersectsBox(r, s.bounds.xmax - 0.1, s.bounds.ymin,
                                                                              s.bounds.xmax, s.bounds.ymax) &&
                                                         maxX(r) == s.bounds.xmax;
                                              });
        EXPECT_TRUE(wallAtTheEnd) << s.name;
        parkedCars += static_cast<int>(rings.size()) - 1;
    }
    EXPECT_GT(parkedCars, 50); // about two per world over 100 worlds
}
