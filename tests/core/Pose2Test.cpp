#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lastmile/core/Pose2.h"

using namespace lastmile;

namespace
{
    double angleError(double a, double b)
    {
        return std::abs(std::remainder(a - b, 2.0 * M_PI));
    }
} // namespace

TEST(Pose2, NormalizeAngleEdgeCases)
{
    EXPECT_EQ(normalizeAngle(0.0), 0.0);
    EXPECT_EQ(normalizeAngle(M_PI), M_PI);
    EXPECT_EQ(normalizeAngle(-M_PI), M_PI); // the interval is (-pi, pi]
    EXPECT_NEAR(normalizeAngle(3.0 * M_PI), M_PI, 1e-12);
    EXPECT_NEAR(normalizeAngle(-3.0 * M_PI), M_PI, 1e-12);
    EXPECT_NEAR(normalizeAngle(2.0 * M_PI), 0.0, 1e-15);
    EXPECT_NEAR(normalizeAngle(M_PI / 2 + 8.0 * M_PI), M_PI / 2, 1e-12);
    EXPECT_NEAR(normalizeAngle(-M_PI / 2 - 8.0 * M_PI), -M_PI / 2, 1e-12);
    EXPECT_GT(normalizeAngle(std::nextafter(-M_PI, 0.0)), -M_PI);
}

// One turn off (a heading plus pi, a difference of two headings) normalizeAngle subtracts 2 pi instead
// of calling std::remainder: it must give remainder's value bit for bit (planner decisions depend on it).
TEST(Pose2, NormalizeAngleOneTurnOffIsRemaindersValueExactly)
{
    const auto reference = [](double a)
    {
        double r = std::remainder(a, 2.0 * M_PI);
        return r <= -M_PI ? r + 2.0 * M_PI : r;
    };
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> oneTurn(-2.6 * M_PI, 2.6 * M_PI);
    for (int i = 0; i < 200000; ++i)
    {
        const double a = oneTurn(rng);
        ASSERT_EQ(normalizeAngle(a), reference(a)) << a;
    }
    for (const double edge : {M_PI, -M_PI, 2.5 * M_PI, -2.5 * M_PI, 2.0 * M_PI, -2.0 * M_PI})
        for (const double a : {std::nextafter(edge, -10.0), edge, std::nextafter(edge, 10.0)})
            EXPECT_EQ(normalizeAngle(a), reference(a)) << a;
}

TEST(Pose2, NormalizeAngleRangeAndEquivalenceOverManyAngles)
{
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> any(-1e4, 1e4);
    for (int i = 0; i < 20000; ++i)
    {
        const double a = any(rng);
        const double n = normalizeAngle(a);
        ASSERT_GT(n, -M_PI);
        ASSERT_LE(n, M_PI);
        ASSERT_LT(angleError(n, a), 1e-9) << a;
        // Wrapping is idempotent.
        ASSERT_EQ(normalizeAngle(n), n);
    }
}

TEST(Pose2, AngleDifferenceIsTheShortRotation)
{
    EXPECT_NEAR(angleDifference(-170.0 * M_PI / 180, 170.0 * M_PI / 180), 20.0 * M_PI / 180, 1e-12);
    EXPECT_NEAR(angleDifference(170.0 * M_PI / 180, -170.0 * M_PI / 180), -20.0 * M_PI / 180, 1e-12);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> any(-20.0, 20.0);
    for (int i = 0; i < 10000; ++i)
    {
        const double to = any(rng), from = any(rng);
        const double d = angleDifference(to, from);
        ASSERT_LE(std::abs(d), M_PI);
        ASSERT_LT(angleError(from + d, to), 1e-9);
    }
}

TEST(Pose2, ComposeAndRelativePoseAreInverse)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> pos(-50.0, 50.0), ang(-10.0, 10.0);
    for (int i = 0; i < 10000; ++i)
    {
        const Pose2 base{pos(rng), pos(rng), ang(rng)};
        const Pose2 target{pos(rng), pos(rng), ang(rng)};
        const Pose2 back = compose(base, relativePose(base, target));
        ASSERT_NEAR(back.x, target.x, 1e-9);
        ASSERT_NEAR(back.y, target.y, 1e-9);
        ASSERT_LT(angleError(back.theta, target.theta), 1e-9);
        const Pose2 local{pos(rng), pos(rng), ang(rng)};
        const Pose2 again = relativePose(base, compose(base, local));
        ASSERT_NEAR(again.x, local.x, 1e-9);
        ASSERT_NEAR(again.y, local.y, 1e-9);
        ASSERT_LT(angleError(again.theta, local.theta), 1e-9);
    }
}

TEST(Pose2, ComposeClosedForm)
{
    // A quarter turn left: the local +x axis is the world +y axis.
    const Pose2 p = compose({1.0, 2.0, M_PI / 2}, {3.0, 0.5, 0.25});
    EXPECT_NEAR(p.x, 1.0 - 0.5, 1e-12);
    EXPECT_NEAR(p.y, 2.0 + 3.0, 1e-12);
    EXPECT_NEAR(p.theta, M_PI / 2 + 0.25, 1e-12);
    EXPECT_TRUE(isFinite(p));
    EXPECT_FALSE(isFinite({std::nan(""), 0.0, 0.0}));
    EXPECT_FALSE(isFinite({0.0, 0.0, INFINITY}));
}
