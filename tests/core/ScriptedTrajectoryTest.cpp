#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/MovingObstacle.h"

using namespace lastmile;

namespace
{
    ScriptedTrajectory twoPoints()
    {
        return ScriptedTrajectory({{0.0, {0.0, 0.0, 0.0}}, {10.0, {10.0, 5.0, M_PI / 2}}});
    }
} // namespace

TEST(ScriptedTrajectory, StandsAtTheEndsBeforeAndAfter)
{
    const ScriptedTrajectory tr = twoPoints();
    const Pose2 before = tr.poseAt(-5.0), after = tr.poseAt(100.0);
    EXPECT_EQ(before.x, 0.0);
    EXPECT_EQ(before.y, 0.0);
    EXPECT_EQ(after.x, 10.0);
    EXPECT_EQ(after.y, 5.0);
    EXPECT_DOUBLE_EQ(after.theta, M_PI / 2);
    EXPECT_EQ(tr.velocityAt(-1.0), Eigen::Vector2d::Zero());
    EXPECT_EQ(tr.velocityAt(10.0), Eigen::Vector2d::Zero());
    EXPECT_EQ(tr.velocityAt(11.0), Eigen::Vector2d::Zero());
}

TEST(ScriptedTrajectory, LinearBetweenWaypoints)
{
    const ScriptedTrajectory tr = twoPoints();
    for (double t = 0.0; t <= 10.0; t += 0.25)
    {
        const Pose2 p = tr.poseAt(t);
        EXPECT_NEAR(p.x, t, 1e-12);
        EXPECT_NEAR(p.y, 0.5 * t, 1e-12);
        EXPECT_NEAR(p.theta, (M_PI / 2) * t / 10.0, 1e-12);
    }
    EXPECT_LT((tr.velocityAt(0.0) - Eigen::Vector2d(1.0, 0.5)).norm(), 1e-12);
    EXPECT_LT((tr.velocityAt(5.0) - Eigen::Vector2d(1.0, 0.5)).norm(), 1e-12);
}

TEST(ScriptedTrajectory, HeadingTurnsTheShortWayRound)
{
    const double a = 170.0 * M_PI / 180, b = -170.0 * M_PI / 180;
    const ScriptedTrajectory tr({{0.0, {0, 0, a}}, {2.0, {0, 0, b}}});
    // Half way: pointing at 180 deg, not at 0 deg.
    EXPECT_NEAR(std::abs(tr.poseAt(1.0).theta), M_PI, 1e-12);
    for (double t = 0.0; t <= 2.0; t += 0.1)
        EXPECT_GT(std::abs(tr.poseAt(t).theta), 169.9 * M_PI / 180);
}

TEST(ScriptedTrajectory, SeveralSegmentsMatchPiecewiseLinearOracle)
{
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> pos(-10.0, 10.0), dt(0.1, 3.0);
    for (int c = 0; c < 50; ++c)
    {
        std::vector<Waypoint> w;
        double t = dt(rng) - 2.0;
        for (int i = 0; i < 6; ++i, t += dt(rng))
            w.push_back({t, {pos(rng), pos(rng), 0.3 * i}});
        const ScriptedTrajectory tr(w);
        for (std::size_t i = 0; i + 1 < w.size(); ++i)
            for (double u : {0.0, 0.3, 0.77})
            {
                const double tt = w[i].t + u * (w[i + 1].t - w[i].t);
                const Pose2 p = tr.poseAt(tt);
                ASSERT_NEAR(p.x, w[i].pose.x + u * (w[i + 1].pose.x - w[i].pose.x), 1e-9);
                ASSERT_NEAR(p.y, w[i].pose.y + u * (w[i + 1].pose.y - w[i].pose.y), 1e-9);
                ASSERT_NEAR(p.theta, 0.3 * (static_cast<double>(i) + u), 1e-9);
                const Eigen::Vector2d v = tr.velocityAt(tt);
                ASSERT_NEAR(v.x(), (w[i + 1].pose.x - w[i].pose.x) / (w[i + 1].t - w[i].t), 1e-9);
            }
    }
}

TEST(ScriptedTrajectory, RejectsNonIncreasingTimesAndHandlesEmpty)
{
    EXPECT_THROW(ScriptedTrajectory({{1.0, {}}, {1.0, {}}}), std::invalid_argument);
    EXPECT_THROW(ScriptedTrajectory({{2.0, {}}, {1.0, {}}}), std::invalid_argument);
    const ScriptedTrajectory empty;
    EXPECT_TRUE(empty.empty());
    EXPECT_EQ(empty.poseAt(3.0).x, 0.0);
    const ScriptedTrajectory single(std::vector<Waypoint>{{4.0, {1.0, 2.0, 0.5}}});
    EXPECT_EQ(single.poseAt(0.0).x, 1.0);
    EXPECT_EQ(single.poseAt(9.0).y, 2.0);
    EXPECT_EQ(single.velocityAt(4.0), Eigen::Vector2d::Zero());
}

TEST(ScriptedTrajectory, NonFiniteInputIsAnErrorNotACrash)
{
    const ScriptedTrajectory tr = twoPoints();
    EXPECT_THROW(tr.poseAt(std::nan("")), std::invalid_argument);
    EXPECT_THROW(tr.velocityAt(std::nan("")), std::invalid_argument);
    EXPECT_EQ(tr.poseAt(INFINITY).x, 10.0);
    EXPECT_EQ(tr.poseAt(-INFINITY).x, 0.0);
    EXPECT_THROW(ScriptedTrajectory(std::vector<Waypoint>{{std::nan(""), {}}}), std::invalid_argument);
    EXPECT_THROW(ScriptedTrajectory({{0.0, {}}, {1.0, {INFINITY, 0.0, 0.0}}}), std::invalid_argument);
}

TEST(SweptFootprints, CoverTheObstacleAtEveryTime)
{
    // A box driving east, then turning north, then standing; a disk on the same route. Oracle: the
    // covering circles (the box's three, the disk) every 2 ms, 32 points of each rim, against the
    // union of the pieces: how far a point lies outside all of them (0 inside or on one).
    MovingObstacle box{"car", ObstacleShape::box(4.5, 1.9),
                       ScriptedTrajectory({{0.0, {0, 0, 0}}, {4.0, {10, 0, 0}}, {6.0, {12, 4, M_PI / 2}}})};
    MovingObstacle disk{"ped", ObstacleShape::disk(0.4), box.trajectory};
    for (const MovingObstacle *o : {&box, &disk})
    {
        const auto pieces = sweptFootprints(*o, 0.0, 7.0, 0.5);
        ASSERT_EQ(pieces.size(), 13u); // 14 pieces of 0.5 s; the last two (standing) are one
        double outsideStraight = 0.0, outsideTurning = 0.0;
        for (int k = 0; k <= 3500; ++k)
        {
            const Pose2 p = o->trajectory.poseAt(k * 2e-3);
            std::vector<Circle> circles{{Eigen::Vector2d(p.x, p.y), o->shape.radius}};
            if (o->shape.type == ObstacleShape::Type::Box)
                circles = CircleFootprint(o->shape.length, o->shape.width).circlesAt(p);
            for (const Circle &c : circles)
                for (int i = 0; i < 32; ++i)
                {
                    const Eigen::Vector2d q =
                        c.centre + c.radius * Eigen::Vector2d(std::cos(i * M_PI / 16), std::sin(i * M_PI / 16));
                    double outside = std::numeric_limits<double>::infinity();
                    for (const auto &piece : pieces)
                        outside =
                            std::min(outside, pointInPolygon(q, piece) ? 0.0 : pointPolygonBoundaryDistance(q, piece));
                    double &worst =
                        (k <= 2000 || o->shape.type == ObstacleShape::Type::Disk) ? outsideStraight : outsideTurning;
                    worst = std::max(worst, outside);
                }
        }
        // Translating (and any disk): an exact cover. A box turning 22.5 degrees per piece bulges out of
        // the hull of three poses by at most rho (1 - cos(5.6 deg)), rho <= 2.7 m: 1.3 cm (measured 0.4 cm).
        EXPECT_LE(outsideStraight, 1e-9) << o->id;
        EXPECT_LE(outsideTurning, 0.013) << o->id;
        RecordProperty(o->id + "_turning_outside_m", std::to_string(outsideTurning));
    }
    // Standing the whole time: one piece.
    const MovingObstacle parked{"parked", ObstacleShape::box(4.5, 1.9),
                                ScriptedTrajectory(std::vector<Waypoint>{{3.0, {20, 0, 0}}})};
    EXPECT_EQ(sweptFootprints(parked, 0.0, 60.0, 0.5).size(), 1u);
    EXPECT_THROW(sweptFootprints(box, 1.0, 0.0, 0.5), std::invalid_argument);
    EXPECT_THROW(sweptFootprints(box, 0.0, 1.0, 0.0), std::invalid_argument);
}
