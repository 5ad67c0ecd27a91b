#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"

#include "ExactGeometry.h"
#include "RandomWorlds.h"

using namespace lastmile;

namespace
{
    const CircleFootprint CAR(4.0, 1.8);
    const CircleFootprint PEDESTRIAN(0.6, 0.5);

    Pose2 randomPose(std::mt19937 &rng, const Bounds &b)
    {
        std::uniform_real_distribution<double> x(b.xmin, b.xmax), y(b.ymin, b.ymax), th(-M_PI, M_PI);
        return {x(rng), y(rng), th(rng)};
    }

    std::vector<Eigen::Vector2d> corners(const CircleFootprint &fp, const Pose2 &pose)
    {
        const auto c = fp.rectangleCorners(pose);
        return {c.begin(), c.end()};
    }

    std::string constructionError(const Bounds &b, const std::vector<StaticObstacle> &obstacles)
    {
        try
        {
            CollisionWorld world(b, obstacles, CAR);
        }
        catch (const std::invalid_argument &e)
        {
            return e.what();
        }
        return "no error";
    }
} // namespace

TEST(CollisionWorld, FootprintCircleCounts)
{
    const CollisionWorld car({0, 0, 10, 10}, {}, CAR);
    const CollisionWorld ped({0, 0, 10, 10}, {}, PEDESTRIAN);
    EXPECT_EQ(car.footprint().circleCount(), 3);
    EXPECT_EQ(ped.footprint().circleCount(), 1);
    EXPECT_EQ(car.pieceCount(), 0u);
    EXPECT_TRUE(car.isValid({5, 5, 0.3}));
    EXPECT_DOUBLE_EQ(ped.clearance({5, 5, 0.0}), 5.0 - 0.5 * PEDESTRIAN.length()); // the rectangle to x = 0
}

TEST(CollisionWorld, IsValidMatchesExactOracleInRandomWorlds)
{
    int valid = 0, invalid = 0;
    for (unsigned seed = 0; seed < 40; ++seed)
    {
        std::mt19937 rng(seed);
        const auto w = test::randomWorld(rng);
        for (const auto *fp : {&CAR, &PEDESTRIAN})
        {
            const CollisionWorld world(w.bounds, w.obstacles, *fp);
            for (int k = 0; k < 150; ++k)
            {
                const Pose2 pose = randomPose(rng, w.bounds);
                const double exact = test::footprintClearance(*fp, pose, w.bounds, w.obstacles);
                if (std::abs(exact) < 1e-9)
                    continue; // touching: either answer is right
                const bool expected = exact > 0.0;
                ASSERT_EQ(world.isValid(pose), expected)
                    << "seed " << seed << " pose " << pose.x << " " << pose.y << " " << pose.theta;
                (expected ? valid : invalid)++;
            }
        }
    }
    EXPECT_GT(valid, 1000);
    EXPECT_GT(invalid, 1000);
}

TEST(CollisionWorld, InflatedIsValidMatchesExactOracle)
{
    int flips = 0; // poses valid plainly but not when inflated: the margin matters
    for (unsigned seed = 100; seed < 130; ++seed)
    {
        std::mt19937 rng(seed);
        const auto w = test::randomWorld(rng);
        const CollisionWorld world(w.bounds, w.obstacles, CAR);
        std::uniform_real_distribution<double> margin(0.0, 0.5);
        for (int k = 0; k < 150; ++k)
        {
            const Pose2 pose = randomPose(rng, w.bounds);
            const double m = margin(rng);
            const double exact = test::footprintClearance(CAR, pose, w.bounds, w.obstacles, m);
            if (std::abs(exact) < 1e-9)
                continue;
            ASSERT_EQ(world.isValid(pose, m), exact > 0.0) << "seed " << seed << " margin " << m;
            flips += exact <= 0.0 && world.isValid(pose);
        }
    }
    EXPECT_GT(flips, 20);
}

TEST(CollisionWorld, ClearanceIsExactWithin1e6)
{
    int checked = 0;
    double worst = 0.0;
    for (unsigned seed = 200; seed < 240; ++seed)
    {
        std::mt19937 rng(seed);
        const auto w = test::randomWorld(rng);
        for (const auto *fp : {&CAR, &PEDESTRIAN})
        {
            const CollisionWorld world(w.bounds, w.obstacles, *fp);
            for (int k = 0; k < 100; ++k)
            {
                const Pose2 pose = randomPose(rng, w.bounds);
                const double exact = test::footprintClearance(*fp, pose, w.bounds, w.obstacles);
                const double got = world.clearance(pose);
                if (exact > 1e-9)
                {
                    worst = std::max(worst, std::abs(got - exact));
                    ASSERT_NEAR(got, exact, 1e-6) << "seed " << seed;
                    ++checked;
                }
                else if (exact < -1e-9)
                {
                    ASSERT_LE(got, 1e-9) << "seed " << seed << ": in collision, clearance must be <= 0";
                }
            }
        }
    }
    EXPECT_GT(checked, 1000);
    std::ostringstream text;
    text << worst;
    RecordProperty("worst_clearance_error", text.str());
}

TEST(CollisionWorld, ObstacleDistanceOfSingleCirclesIsExact)
{
    std::mt19937 rng(17);
    const auto w = test::randomWorld(rng);
    const CollisionWorld world(w.bounds, w.obstacles, PEDESTRIAN);
    std::uniform_real_distribution<double> pos(-5.0, 35.0), rad(0.0, 1.0);
    int checked = 0;
    for (int k = 0; k < 2000; ++k)
    {
        const Circle c{Eigen::Vector2d(pos(rng), pos(rng)), rad(rng)};
        double exact = std::numeric_limits<double>::infinity();
        for (const auto &o : w.obstacles)
            exact = std::min(exact, test::circleObstacleDistance(c, o));
        if (std::abs(exact) < 1e-9)
            continue;
        EXPECT_EQ(world.isCircleFree(c), exact > 0.0);
        if (exact > 0.0)
        {
            EXPECT_NEAR(world.obstacleDistance(c), exact, 1e-6);
            ++checked;
        }
        else
            EXPECT_LE(world.obstacleDistance(c), 1e-9);
    }
    EXPECT_GT(checked, 500);
    const CollisionWorld empty(w.bounds, {}, PEDESTRIAN);
    EXPECT_EQ(empty.obstacleDistance({Eigen::Vector2d(1, 1), 0.3}), std::numeric_limits<double>::infinity());
}

TEST(CollisionWorld, CirclesJustFreeOrJustHittingAgreeWithTheExactOracle)
{
    // Every circle's radius is its centre's exact obstacle distance give or take up to 5 cm, so each answer
    // is decided at an obstacle's edge, in and around the obstacles' bounding boxes: a query answered
    // without FCL must still be exact there. The second world adds a disk 2 km away (coarse cells).
    int freeCount = 0, hitCount = 0;
    for (unsigned seed = 200; seed < 215; ++seed)
    {
        std::mt19937 rng(seed);
        const auto w = test::randomWorld(rng);
        for (bool farDisk : {false, true})
        {
            std::vector<StaticObstacle> obstacles = w.obstacles;
            if (farDisk)
                obstacles.push_back(DiskObstacle{Eigen::Vector2d(2000.0, 2000.0), 1.0});
            const CollisionWorld world({-10.0, -10.0, 40.0, 40.0}, obstacles, PEDESTRIAN);
            std::uniform_real_distribution<double> pos(-3.0, 33.0), delta(-0.05, 0.05);
            for (int k = 0; k < 400; ++k)
            {
                const Eigen::Vector2d centre(pos(rng), pos(rng));
                double reach = std::numeric_limits<double>::infinity();
                for (const auto &o : obstacles)
                    reach = std::min(reach, test::circleObstacleDistance({centre, 0.0}, o));
                if (!(reach > 1e-6))
                    continue; // inside an obstacle
                const Circle c{centre, std::max(0.0, reach + delta(rng))};
                const double exact = reach - c.radius;
                if (std::abs(exact) < 1e-9)
                    continue;
                ASSERT_EQ(world.isCircleFree(c), exact > 0.0) << "seed " << seed << " far disk " << farDisk
                                                              << " centre " << centre.transpose() << " r " << c.radius;
                (exact > 0.0 ? freeCount : hitCount)++;
            }
        }
    }
    EXPECT_GT(freeCount, 3000);
    EXPECT_GT(hitCount, 3000);
}

TEST(CollisionWorld, DiskWorldsAnswerAsFclAndTheExactOracle)
{
    // A world of a few disks and point disks is asked without FCL; the same world with one more piece (a
    // triangle far away) goes through FCL. Both must answer every circle alike, touching ones included
    // (radius exactly the centre distance less the disk's radius), and as the exact oracle away from touching.
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> pos(0.0, 30.0), rad(0.0, 2.0), delta(-0.05, 0.05);
    int compared = 0, hits = 0;
    for (int world = 0; world < 20; ++world)
    {
        std::vector<StaticObstacle> disks;
        for (int i = 0; i < 15; ++i)
            disks.push_back(DiskObstacle{Eigen::Vector2d(pos(rng), pos(rng)), rad(rng)});
        PointsObstacle points;
        points.points = {Eigen::Vector2d(pos(rng), pos(rng)), Eigen::Vector2d(pos(rng), pos(rng))};
        disks.push_back(points);
        std::vector<StaticObstacle> withTriangle = disks;
        withTriangle.push_back(PolygonObstacle{{{900.0, 900.0}, {901.0, 900.0}, {900.0, 901.0}}});
        const CollisionWorld direct({0.0, 0.0, 30.0, 30.0}, disks, PEDESTRIAN);
        const CollisionWorld viaFcl({0.0, 0.0, 30.0, 30.0}, withTriangle, PEDESTRIAN);
        for (int k = 0; k < 500; ++k)
        {
            const Eigen::Vector2d centre(pos(rng), pos(rng));
            const auto &near = std::get<DiskObstacle>(disks[static_cast<std::size_t>(k) % 15]);
            const double touching = (centre - near.centre).norm() - near.radius;
            const double r = k % 3 == 0 ? rad(rng) : std::max(0.0, touching + (k % 3 == 1 ? 0.0 : delta(rng)));
            const Circle c{centre, r};
            const bool got = direct.isCircleFree(c);
            ASSERT_EQ(got, viaFcl.isCircleFree(c)) << "world " << world << " circle " << k;
            double exact = std::numeric_limits<double>::infinity();
            for (const auto &o : disks)
                exact = std::min(exact, test::circleObstacleDistance(c, o));
            if (std::abs(exact) > 1e-9)
            {
                ASSERT_EQ(got, exact > 0.0) << "world " << world << " circle " << k;
            }
            ++compared;
            hits += got ? 0 : 1;
        }
    }
    EXPECT_EQ(compared, 10000);
    EXPECT_GT(hits, 2000);
    EXPECT_LT(hits, 8000);
}

TEST(CollisionWorld, BoundsAreCheckedWithTheExactRectangle)
{
    // The scenario format's rule: the rectangle inside the closed bounds box, touching allowed. The rear
    // circle of this pose sticks 0.45 m out of the box although the rectangle only touches two edges.
    const CollisionWorld world({0, 0, 20, 20}, {}, CAR);
    const Pose2 corner{2.0, 0.9, 0.0};
    ASSERT_LT(CAR.circleAt(corner, 0).centre.x() - CAR.radius(), -0.4);
    EXPECT_TRUE(world.isValid(corner));
    EXPECT_DOUBLE_EQ(world.boundsDistance(corner), 0.0);
    EXPECT_DOUBLE_EQ(world.clearance(corner), 0.0);
    EXPECT_FALSE(world.isValid({2.0, 0.899, 0.0}));
    EXPECT_NEAR(world.clearance({2.0, 0.899, 0.0}), -0.001, 1e-12);
    EXPECT_FALSE(world.isValid(corner, 0.01)); // inflation keeps the rectangle that far inside
    EXPECT_TRUE(world.isValid({2.02, 0.92, 0.0}, 0.01));
    // Rotated by 90 degrees the car's length runs along y.
    EXPECT_TRUE(world.isValid({0.9 + 1e-9, 2.0 + 1e-9, M_PI / 2}));
    EXPECT_FALSE(world.isValid({0.9 + 1e-9, 1.999, M_PI / 2}));
    EXPECT_NEAR(world.clearance({5.0, 10.0, 0.0}), 3.0, 1e-12); // 2 m half length from x = 5
    // Against the test's own corner arithmetic, for random poses and both footprints.
    std::mt19937 rng(5);
    const Bounds b{-3.0, 1.0, 7.0, 12.0};
    int outside = 0;
    for (const auto *fp : {&CAR, &PEDESTRIAN})
    {
        const CollisionWorld w(b, {}, *fp);
        for (int k = 0; k < 2000; ++k)
        {
            const Pose2 pose = randomPose(rng, b);
            const double exact = test::rectangleBoundsDistance(*fp, pose, b);
            ASSERT_NEAR(w.boundsDistance(pose), exact, 1e-12);
            if (std::abs(exact) > 1e-9)
            {
                ASSERT_EQ(w.isValid(pose), exact > 0.0);
            }
            outside += exact < 0.0;
        }
    }
    EXPECT_GT(outside, 400);
}

TEST(CollisionWorld, CircleWhollyInsideLargePolygonOrGridBlockCollides)
{
    // A non-convex, clockwise U-shaped polygon 40 m wide; the circle sits deep inside one arm.
    PolygonObstacle u;
    u.vertices = {{0, 30}, {10, 30}, {10, 10}, {30, 10}, {30, 30}, {40, 30}, {40, 0}, {0, 0}};
    OccupancyGridObstacle block;
    block.origin = Eigen::Vector2d(50, 0);
    block.resolution = 0.5;
    block.cols = block.rows = 40;
    block.occupied.assign(1600, 1);
    const CollisionWorld world({-10, -10, 80, 40}, {u, block}, PEDESTRIAN);
    for (const Eigen::Vector2d &centre : {Eigen::Vector2d(5, 20), Eigen::Vector2d(20, 5), Eigen::Vector2d(60, 10)})
    {
        const Circle c{centre, 0.5};
        EXPECT_FALSE(world.isCircleFree(c));
        EXPECT_LE(world.obstacleDistance(c), 0.0);
        EXPECT_FALSE(world.isValid({centre.x(), centre.y(), 0.0}));
        EXPECT_LE(world.clearance({centre.x(), centre.y(), 0.0}), 0.0);
    }
    // The U's notch is free.
    EXPECT_TRUE(world.isValid({20, 20, 0.0}));
    EXPECT_NEAR(world.clearance({20, 20, 0.0}), 10.0 - PEDESTRIAN.radius(), 1e-6);
}

TEST(CollisionWorld, ExactRectangleHitImpliesInvalid)
{
    // Oracle: core's exact rectangle geometry (Geometry2D.h), cross-checked against this test's own.
    int hits = 0, outside = 0;
    for (unsigned seed = 300; seed < 340; ++seed)
    {
        std::mt19937 rng(seed);
        const auto w = test::randomWorld(rng);
        Scenario scenario;
        scenario.bounds = w.bounds;
        scenario.staticObstacles = w.obstacles;
        for (const auto *fp : {&CAR, &PEDESTRIAN})
        {
            const CollisionWorld world(w.bounds, w.obstacles, *fp);
            for (int k = 0; k < 100; ++k)
            {
                const Pose2 pose = randomPose(rng, w.bounds);
                const RectangleCorners rect = fp->rectangleCorners(pose);
                const bool hit = rectangleHitsStaticObstacle(rect, scenario);
                const bool out = !rectangleInsideBounds(rect, w.bounds);
                bool ownHit = false;
                for (const auto &o : w.obstacles)
                    ownHit = ownHit || test::rectangleHits(corners(*fp, pose), o);
                ASSERT_EQ(ownHit, hit) << "seed " << seed << ": the two exact oracles disagree";
                ASSERT_EQ(test::rectangleOutOfBounds(corners(*fp, pose), w.bounds), out);
                if (hit || out)
                {
                    ASSERT_FALSE(world.isValid(pose)) << "seed " << seed << " rectangle hits but circles are free";
                    hits += hit;
                    outside += out;
                }
            }
        }
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(outside, 100);
}

TEST(CollisionWorld, ConcurrentQueriesAgreeWithSerial)
{
    std::mt19937 rng(55);
    const auto w = test::randomWorld(rng);
    const CollisionWorld world(w.bounds, w.obstacles, CAR);
    std::vector<Pose2> poses;
    for (int k = 0; k < 1000; ++k)
        poses.push_back(randomPose(rng, w.bounds));
    std::vector<double> serial;
    for (const auto &p : poses)
        serial.push_back(world.clearance(p) + (world.isValid(p) ? 1000.0 : 0.0));
    std::vector<std::vector<double>> results(4);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < results.size(); ++t)
        threads.emplace_back(
            [&, t]
            {
                for (const auto &p : poses)
                    results[t].push_back(world.clearance(p) + (world.isValid(p) ? 1000.0 : 0.0));
            });
    for (auto &th : threads)
        th.join();
    for (const auto &r : results)
        EXPECT_EQ(r, serial);
}

TEST(CollisionWorld, BuildsFromScenario)
{
    Scenario s;
    s.bounds = {-10, -10, 40, 40};
    s.vehicle.length = 4.0;
    s.vehicle.width = 1.8;
    s.staticObstacles.push_back(DiskObstacle{Eigen::Vector2d(10, 0), 1.0});
    const CollisionWorld world(s);
    EXPECT_EQ(world.footprint().circleCount(), 3);
    EXPECT_EQ(world.pieceCount(), 1u);
    // Front circle centre at x = 4/3, radius sqrt(16 + 9 * 3.24) / 6.
    EXPECT_NEAR(world.clearance({0, 0, 0}), 10.0 - 1.0 - 4.0 / 3.0 - CAR.radius(), 1e-6);
    EXPECT_FALSE(world.isValid({8.0, 0.0, 0.0}));
}

TEST(CollisionWorld, BadInputGetsClearErrors)
{
    const Bounds b{0, 0, 10, 10};
    EXPECT_NE(constructionError({0, 0, 0, 10}, {}).find("bounds are empty"), std::string::npos);
    EXPECT_NE(constructionError({0, 0, INFINITY, 10}, {}).find("bounds must be finite"), std::string::npos);
    EXPECT_NE(constructionError(b, {DiskObstacle{Eigen::Vector2d(1, 1), -1.0}}).find("static obstacle 0 (disk)"),
              std::string::npos);
    EXPECT_NE(constructionError(b, {DiskObstacle{Eigen::Vector2d(1, 1), 1.0}, PolygonObstacle{{{0, 0}, {1, 1}}}})
                  .find("static obstacle 1 (polygon): polygon has 2 vertices"),
              std::string::npos);
    EXPECT_NE(constructionError(b, {PolygonObstacle{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}}).find("not simple"),
              std::string::npos);
    EXPECT_NE(constructionError(b, {PointsObstacle{0.1, {{1, 1}, {NAN, 2}}}}).find("point 1 is not finite"),
              std::string::npos);
    OccupancyGridObstacle g;
    g.cols = 3;
    g.rows = 3;
    g.occupied.assign(8, 1);
    EXPECT_NE(constructionError(b, {g}).find("static obstacle 0 (occupancy_grid)"), std::string::npos);
    g.occupied.assign(9, 1);
    g.resolution = 0.0;
    EXPECT_NE(constructionError(b, {g}).find("resolution"), std::string::npos);

    const CollisionWorld world(b, {}, CAR);
    EXPECT_FALSE(world.isValid({NAN, 1, 0}));
    EXPECT_FALSE(world.isValid({5, 5, INFINITY}));
    EXPECT_THROW(world.isValid({5, 5, 0}, -0.1), std::invalid_argument);
    EXPECT_THROW(world.isValid({5, 5, 0}, NAN), std::invalid_argument);
    EXPECT_THROW(world.clearance({NAN, 5, 0}), std::invalid_argument);
}
