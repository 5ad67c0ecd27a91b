#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/core/GeneratedWorlds.h"
#include "lastmile/core/Geometry2D.h"

using namespace lastmile;

namespace
{
    const GeneratedWorldKind KINDS[] = {GeneratedWorldKind::ParkingAisles, GeneratedWorldKind::Warehouse,
                                        GeneratedWorldKind::CampusGrid, GeneratedWorldKind::PolygonBuildings};

    std::vector<std::vector<Eigen::Vector2d>> polygonsOf(const Scenario &s)
    {
        std::vector<std::vector<Eigen::Vector2d>> out;
        for (const StaticObstacle &o : s.staticObstacles)
            out.push_back(std::get<PolygonObstacle>(o).vertices);
        return out;
    }

    /** The exact car rectangle at \e pose is inside the bounds and touches no obstacle. */
    bool footprintFree(const Scenario &s, const Pose2 &pose)
    {
        const RectangleCorners r = orientedRectangle(pose, s.vehicle.length, s.vehicle.width);
        return rectangleInsideBounds(r, s.bounds) && !rectangleHitsStaticObstacle(r, s);
    }
} // namespace

TEST(GeneratedWorlds, SameSeedSameWorldOtherSeedOtherWorld)
{
    for (GeneratedWorldKind kind : KINDS)
        for (std::uint64_t seed = 1; seed <= 30; ++seed)
        {
            const Scenario a = makeGeneratedWorld(kind, seed), b = makeGeneratedWorld(kind, seed);
            EXPECT_EQ(a.name, std::string(toString(kind)) + "_" + std::to_string(seed));
            ASSERT_EQ(polygonsOf(a), polygonsOf(b)) << a.name;
            EXPECT_EQ(a.start.pose.x, b.start.pose.x);
            EXPECT_EQ(a.goal.pose.y, b.goal.pose.y);
            EXPECT_NE(polygonsOf(a), polygonsOf(makeGeneratedWorld(kind, seed + 1000))) << a.name;
        }
}

TEST(GeneratedWorlds, StartAndGoalFootprintsAreFreeByExactGeometry)
{
    for (GeneratedWorldKind kind : KINDS)
        for (std::uint64_t seed = 1; seed <= 100; ++seed)
        {
            const Scenario s = makeGeneratedWorld(kind, seed);
            ASSERT_FALSE(s.staticObstacles.empty()) << s.name;
            EXPECT_TRUE(footprintFree(s, s.start.pose)) << s.name << " start";
            EXPECT_TRUE(footprintFree(s, s.goal.pose)) << s.name << " goal";
            EXPECT_EQ(s.vehicle.maxCurvatureRate, GeneratedWorlds::MAX_CURVATURE_RATE);
            EXPECT_GT(std::hypot(s.goal.pose.x - s.start.pose.x, s.goal.pose.y - s.start.pose.y), 10.0) << s.name;
        }
    // Control: the same check rejects a start moved onto the first obstacle's first vertex.
    Scenario blocked = makeWarehouseWorld(1);
    const Eigen::Vector2d corner = polygonsOf(blocked).front().front();
    EXPECT_FALSE(footprintFree(blocked, {corner.x(), corner.y(), 0.0}));
}

TEST(GeneratedWorlds, PolygonsAreClosedSimpleRingsInsideTheBounds)
{
    for (GeneratedWorldKind kind : KINDS)
        for (std::uint64_t seed = 1; seed <= 100; ++seed)
        {
            const Scenario s = makeGeneratedWorld(kind, seed);
            for (const std::vector<Eigen::Vector2d> &ring : polygonsOf(s))
            {
                ASSERT_GE(ring.size(), 3u);
                // Closed implicitly: no repeated closing vertex, nothing a loader would merge away.
                EXPECT_GT((ring.front() - ring.back()).norm(), 1e-6) << s.name;
                EXPECT_EQ(mergeNearVertices(ring, 1e-6).size(), ring.size()) << s.name;
                EXPECT_TRUE(isSimplePolygon(ring)) << s.name;
                EXPECT_GT(polygonSignedArea2(ring), 0.0) << s.name << ": counter-clockwise";
                EXPECT_TRUE(polygonInsideBounds(ring, s.bounds)) << s.name;
            }
        }
    // Control: the simplicity check rejects a bow tie.
    EXPECT_FALSE(isSimplePolygon(std::vector<Eigen::Vector2d>{{0, 0}, {1, 1}, {1, 0}, {0, 1}}));
}

TEST(GeneratedWorlds, PolygonBuildingsMixConvexAndConcaveShapes)
{
    int convex = 0, concave = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
        for (const std::vector<Eigen::Vector2d> &ring : polygonsOf(makePolygonBuildingsWorld(seed)))
        {
            bool isConvex = true;
            for (std::size_t i = 0; i < ring.size(); ++i)
                isConvex = isConvex && orient2(ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]) > 0;
            ++(isConvex ? convex : concave);
        }
    EXPECT_GT(convex, 20);
    EXPECT_GT(concave, 20);
}
