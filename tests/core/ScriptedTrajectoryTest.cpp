#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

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
