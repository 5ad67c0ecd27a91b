// Safe intervals against brute-force oracles: 1 ms time sampling of the circle model and of the
// exact shapes, dense sampling of the swept segment, time-shift invariance.

#include <gtest/gtest.h>

#include "TimingTestSupport.h"
#include "lastmile/timing/ConstantVelocityPrediction.h"
#include "lastmile/timing/SafeIntervalCalculator.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    SafeIntervalOptions horizon(double a, double b)
    {
        SafeIntervalOptions o;
        o.horizonStart = a;
        o.horizonEnd = b;
        return o;
    }

    /** Circle-model collision at time t, brute force over every circle pair. */
    bool circlesMeet(const std::vector<Circle> &probe, const ObstaclePrediction &o, double t)
    {
        std::vector<double> offsets;
        double r = 0.0;
        o.coveringCircles(offsets, r);
        const Pose2 p = o.poseAt(t);
        for (double d : offsets)
        {
            const Eigen::Vector2d c(p.x + d * std::cos(p.theta), p.y + d * std::sin(p.theta));
            for (const Circle &q : probe)
                if ((c - q.centre).norm() <= q.radius + r + o.uncertaintyRadius(t))
                    return true;
        }
        return false;
    }

    bool insideAny(const IntervalList &list, double t)
    {
        return findInterval(list, t) >= 0;
    }

    std::shared_ptr<ScriptedObstaclePrediction> randomWalker(std::mt19937 &rng, const ObstacleShape &shape, bool turn)
    {
        std::uniform_real_distribution<double> pos(-8.0, 8.0), ang(-3.14, 3.14);
        std::vector<Waypoint> w;
        double t = 0.5;
        for (int k = 0; k < 3; ++k)
        {
            const double th = turn ? ang(rng) : 0.3;
            w.push_back({t, {pos(rng), pos(rng), th}});
            t += 2.0 + 3.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        }
        return std::make_shared<ScriptedObstaclePrediction>(makeObstacle(shape, w));
    }
} // namespace

TEST(SafeIntervals, ExactIntervalsMatchOneMillisecondSampling)
{
    const CircleFootprint car(4.0, 1.8);
    const SafeIntervalCalculator calc(car, horizon(0.0, 12.0));
    int withCollision = 0;
    for (unsigned seed = 0; seed < 40; ++seed)
    {
        std::mt19937 rng(seed);
        auto obstacle = randomWalker(rng, ObstacleShape::disk(0.3 + 0.1 * (seed % 5)), false);
        const std::vector<Circle> probe = car.circlesAt({0.0, 0.0, 0.2 * seed});
        const IntervalList hits = calc.collisionIntervals(probe, *obstacle);
        withCollision += hits.empty() ? 0 : 1;
        for (int k = 0; k <= 12000; ++k)
        {
            const double t = k * 1e-3;
            const bool sampled = circlesMeet(probe, *obstacle, t);
            if (sampled)
            {
                ASSERT_TRUE(insideAny(hits, t)) << "seed " << seed << " t " << t;
            }
            // Exact for translating disks: samples 1 ms inside a computed interval collide.
            const bool deepInside = insideAny(hits, t - 1e-3) && insideAny(hits, t + 1e-3) && insideAny(hits, t);
            if (deepInside)
            {
                ASSERT_TRUE(sampled) << "seed " << seed << " t " << t;
            }
        }
    }
    EXPECT_GT(withCollision, 5); // the oracle actually saw collisions
}

TEST(SafeIntervals, TurningBoxIsConservativeAndTight)
{
    const CircleFootprint car(4.0, 1.8);
    const SafeIntervalCalculator calc(car, horizon(0.0, 12.0));
    double excess = 0.0;
    int hitsSeen = 0;
    for (unsigned seed = 0; seed < 30; ++seed)
    {
        std::mt19937 rng(100 + seed);
        auto obstacle = randomWalker(rng, ObstacleShape::box(4.5, 1.9), true);
        const Pose2 node{0.0, 0.0, 0.1 * seed};
        const std::vector<Circle> probe = car.circlesAt(node);
        const IntervalList hits = calc.collisionIntervals(probe, *obstacle);
        for (int k = 0; k <= 12000; ++k)
        {
            const double t = k * 1e-3;
            // Circle model and exact rectangles, both must be inside the computed intervals.
            if (circlesMeet(probe, *obstacle, t))
            {
                ASSERT_TRUE(insideAny(hits, t)) << "seed " << seed << " t " << t;
            }
            if (rectanglesOverlap(node, 4.0, 1.8, obstacle->poseAt(t), 4.5, 1.9))
            {
                ++hitsSeen;
                ASSERT_TRUE(insideAny(hits, t)) << "exact overlap outside intervals, seed " << seed;
            }
            if (insideAny(hits, t) && !circlesMeet(probe, *obstacle, t))
                excess += 1e-3;
        }
    }
    EXPECT_GT(hitsSeen, 0);
    // The turning bound adds little: under 10 ms of excess per case on average.
    EXPECT_LT(excess / 30.0, 0.01);
}

TEST(SafeIntervals, GrowingUncertaintyNeverUnderestimatesCollision)
{
    const CircleFootprint car(4.0, 1.8);
    const SafeIntervalCalculator calc(car, horizon(0.0, 10.0));
    for (unsigned seed = 0; seed < 30; ++seed)
    {
        std::mt19937 rng(500 + seed);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        const ConstantVelocityPrediction cv(ObstacleShape::disk(0.4), 0.0, {6.0 * u(rng), 6.0 + 2.0 * u(rng), 0.0},
                                            {1.5 * u(rng), -1.5 + 0.5 * u(rng)}, 0.1, 0.3, 2.0);
        const std::vector<Circle> probe = car.circlesAt({0.0, 0.0, 0.0});
        const IntervalList hits = calc.collisionIntervals(probe, cv);
        double excess = 0.0;
        for (int k = 0; k <= 10000; ++k)
        {
            const double t = k * 1e-3;
            const bool sampled = circlesMeet(probe, cv, t);
            if (sampled)
            {
                ASSERT_TRUE(insideAny(hits, t)) << "seed " << seed << " t " << t;
            }
            else if (insideAny(hits, t))
                excess += 1e-3;
        }
        EXPECT_LE(excess, 0.01) << "seed " << seed; // bisection to 1 ms per boundary
    }
}

TEST(SafeIntervals, ShiftingObstacleTimesShiftsIntervals)
{
    const CircleFootprint car(4.0, 1.8);
    for (unsigned seed = 0; seed < 20; ++seed)
    {
        std::mt19937 rng(900 + seed);
        auto obstacle =
            randomWalker(rng, seed % 2 ? ObstacleShape::box(3.0, 1.5) : ObstacleShape::disk(0.6), seed % 3 == 0);
        const double tau = 0.37 * (seed + 1);
        const SafeIntervalCalculator calc(car, horizon(-5.0, 30.0));
        const SafeIntervalCalculator shiftedCalc(car, horizon(-5.0 + tau, 30.0 + tau));
        const std::vector<Circle> probe = car.circlesAt({1.0, -1.0, 0.5});
        const IntervalList a = calc.collisionIntervals(probe, *obstacle);
        const IntervalList b = shiftedCalc.collisionIntervals(probe, obstacle->shifted(tau));
        ASSERT_EQ(a.size(), b.size()) << "seed " << seed;
        for (std::size_t k = 0; k < a.size(); ++k)
        {
            EXPECT_NEAR(a[k].begin + tau, b[k].begin, 1e-6);
            EXPECT_NEAR(a[k].end + tau, b[k].end, 1e-6);
        }
    }
}

TEST(SafeIntervals, SegmentCoverContainsEverySweptCircle)
{
    const CircleFootprint car(4.0, 1.8);
    const SafeIntervalCalculator calc(car, horizon(0.0, 10.0));
    for (unsigned seed = 0; seed < 20; ++seed)
    {
        std::mt19937 rng(1300 + seed);
        const GeometricPath path = randomPath(rng, 6);
        const PathGeometry g = linearPathGeometry(path);
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            const PathNode &a = path[i], &b = path[i + 1];
            const double ds = b.s - a.s;
            const double chord = std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y);
            const double rate = std::abs(angleDifference(b.pose.theta, a.pose.theta)) / ds;
            const std::vector<Circle> cover = calc.segmentCover(g, a.s, b.s, chord / ds, rate);
            for (int k = 0; k <= 1000; ++k)
            {
                const Pose2 p = g(a.s + ds * k / 1000.0).pose;
                for (const Circle &c : car.circlesAt(p))
                {
                    bool contained = false;
                    for (const Circle &C : cover)
                        contained = contained || (c.centre - C.centre).norm() + c.radius <= C.radius + 1e-12;
                    ASSERT_TRUE(contained) << "seed " << seed << " segment " << i << " k " << k;
                }
            }
            // ... and it is not wasteful: no cover circle is more than sweepInflation larger.
            for (const Circle &C : cover)
                EXPECT_LE(C.radius, car.radius() + 0.1 + 1e-12);
        }
    }
}

TEST(SafeIntervals, SafeIntervalsAreTheComplementWithinTheHorizon)
{
    const CircleFootprint car(4.0, 1.8);
    const SafeIntervalCalculator calc(car, horizon(0.0, 20.0));
    const GeometricPath path = straightPath(8, 1.0);
    ObstacleList obstacles{crossingObstacle(path, 3, 5.0, 1.0, ObstacleShape::disk(0.5)),
                           crossingObstacle(path, 5, 12.0, 2.0, ObstacleShape::disk(0.5))};
    const std::vector<Circle> probe = car.circlesAt(path[4].pose);
    const IntervalList safe = calc.safeIntervals(probe, obstacles);
    ASSERT_EQ(safe.size(), 3u);
    EXPECT_DOUBLE_EQ(safe.front().begin, 0.0);
    EXPECT_DOUBLE_EQ(safe.back().end, 20.0);
    for (int k = 0; k <= 20000; ++k)
    {
        const double t = k * 1e-3;
        const bool hit = circlesMeet(probe, *obstacles[0], t) || circlesMeet(probe, *obstacles[1], t);
        if (hit)
        {
            EXPECT_FALSE(insideAny(safe, t) && insideAny(safe, t - 1e-3) && insideAny(safe, t + 1e-3)) << t;
        }
    }
}

// Waypoints 1e-300 s apart (a jump): the speed's square overflows; the contact times must still be
// right, not NaN (which made a start far from the obstacle "in collision at the start time").
TEST(SafeIntervals, AJumpBetweenWaypointsAFewUlpsApartIsHandled)
{
    const CircleFootprint car(4.0, 1.8);
    const auto jumper = std::make_shared<ScriptedObstaclePrediction>(
        makeObstacle(ObstacleShape::box(6.0, 2.2), {{0.0, {20.0, 14.0, 0.0}}, {1e-300, {20.0, -14.0, 0.0}}}));
    const SafeIntervalCalculator calc(car, horizon(0.0, 10.0));
    EXPECT_TRUE(calc.collisionIntervals(car.circlesAt({0.0, 0.0, 0.0}), *jumper).empty()); // far from both
    const IntervalList there = calc.collisionIntervals(car.circlesAt({20.0, -14.0, 0.0}), *jumper);
    ASSERT_EQ(there.size(), 1u); // where it lands: from the jump to the horizon
    EXPECT_LE(there[0].begin, 1e-9);
    EXPECT_GE(there[0].end, 10.0);
    const IntervalList before = calc.collisionIntervals(car.circlesAt({20.0, 14.0, 0.0}), *jumper);
    ASSERT_EQ(before.size(), 1u); // where it starts: only at the very beginning
    EXPECT_LE(before[0].end, 1e-6);
}
