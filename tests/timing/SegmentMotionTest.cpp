// The segment motion model, its exact feasible durations and the minimum traversal time,
// against brute-force scans, finite differences and a fine time-stepping simulation.

#include <gtest/gtest.h>

#include <random>

#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/SegmentMotion.h"

using namespace lastmile::timing;

TEST(SegmentMotion, EndValuesAndDerivativesMatchFiniteDifferences)
{
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial)
    {
        const SegmentMotion m{0.2 + 2.0 * u(rng), 0.3 + 3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng)};
        EXPECT_NEAR(m.distanceAt(0.0), 0.0, 1e-12);
        EXPECT_NEAR(m.distanceAt(m.dt), m.ds, 1e-12);
        EXPECT_NEAR(m.speedAt(0.0), m.v0, 1e-12);
        EXPECT_NEAR(m.speedAt(m.dt), m.v1, 1e-12);
        EXPECT_NEAR(m.accelerationAt(0.0), m.startAcceleration(), 1e-12);
        for (int k = 1; k < 10; ++k)
        {
            const double tau = m.dt * k / 10.0, h = 1e-6;
            EXPECT_NEAR((m.distanceAt(tau + h) - m.distanceAt(tau - h)) / (2 * h), m.speedAt(tau), 1e-6);
            EXPECT_NEAR((m.speedAt(tau + h) - m.speedAt(tau - h)) / (2 * h), m.accelerationAt(tau), 1e-6);
        }
    }
}

TEST(SegmentMotion, SufficientLimitsImplyContinuousLimits)
{
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const MotionLimits lim{3.0, 1.0};
    int accepted = 0;
    for (int trial = 0; trial < 20000; ++trial)
    {
        const SegmentMotion m{0.2 + 2.0 * u(rng), 0.2 + 4.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng)};
        if (m.limitViolation(lim) > 0.0)
            continue;
        ++accepted;
        for (int k = 0; k <= 200; ++k)
        {
            const double tau = m.dt * k / 200.0;
            ASSERT_GE(m.speedAt(tau), -1e-12);
            ASSERT_LE(m.speedAt(tau), lim.maxSpeed + 1e-12);
            ASSERT_LE(std::abs(m.accelerationAt(tau)), lim.maxAccel + 1e-12);
        }
    }
    EXPECT_GT(accepted, 500);
}

TEST(SegmentMotion, FeasibleDurationsMatchBruteForceScan)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const MotionLimits lim{3.0, 1.0};
    for (int trial = 0; trial < 300; ++trial)
    {
        const double ds = 0.3 + 1.5 * u(rng), v0 = 3.0 * u(rng);
        const double v1 = trial % 4 == 0 ? 0.0 : 3.0 * u(rng);
        const IntervalList set = feasibleDurations(ds, v0, v1, lim);
        for (int k = 1; k <= 4000; ++k)
        {
            const double dt = 0.005 * k;
            const bool brute = SegmentMotion{ds, dt, v0, v1}.limitViolation(lim) <= 0.0;
            bool inSet = false, nearEdge = false;
            for (const TimeInterval &J : set)
            {
                inSet = inSet || J.contains(dt);
                nearEdge = nearEdge || std::abs(dt - J.begin) < 1e-9 || std::abs(dt - J.end) < 1e-9;
            }
            if (!nearEdge)
            {
                ASSERT_EQ(brute, inSet) << "ds " << ds << " v0 " << v0 << " v1 " << v1 << " dt " << dt;
            }
        }
    }
}

TEST(SegmentMotion, ReachableEndSpeedsAreTheConstantAccelerationExtremes)
{
    const MotionLimits lim{3.0, 1.0};
    const TimeInterval r = reachableEndSpeeds(2.0, 1.0, lim);
    EXPECT_NEAR(r.begin, 0.0, 1e-12);          // 1 - 4 < 0: can stop
    EXPECT_NEAR(r.end, std::sqrt(5.0), 1e-12); // sqrt(1 + 4)
    // At the extremes the constant-acceleration duration is feasible.
    const double dt = 2.0 * 2.0 / (1.0 + r.end);
    EXPECT_LE(SegmentMotion({2.0, dt, 1.0, r.end}).limitViolation(lim), 1e-12);
    EXPECT_TRUE(feasibleDurations(2.0, 1.0, r.end * (1 - 1e-6), lim).size() > 0);
    EXPECT_TRUE(feasibleDurations(2.0, 1.0, r.end * 1.01, lim).empty());
}

TEST(MinimumTraversalTime, MatchesFineTimeSteppingOfTheBangBangProfile)
{
    const MotionLimits lim{3.0, 1.0};
    for (double length : {0.5, 3.0, 9.0, 25.0})
        for (double v0 : {0.0, 0.5, 0.9})
        {
            // Simulate: speed = min(vmax, forward envelope, braking envelope) at the current s.
            const double h = 1e-5;
            double s = 0.0, v = v0, t = 0.0;
            while (s < length - 1e-9 && t < 100.0)
            {
                const double brake = std::sqrt(std::max(0.0, 2.0 * lim.maxAccel * (length - s)));
                v = std::min({lim.maxSpeed, v + lim.maxAccel * h, brake});
                if (v < 1e-6)
                    v = 1e-6;
                s += v * h;
                t += h;
            }
            EXPECT_NEAR(minimumTraversalTime(length, v0, lim), t, 0.01) << length << " " << v0;
        }
    EXPECT_TRUE(std::isinf(minimumTraversalTime(1.0, 3.0, lim))); // cannot stop within 1 m from 3 m/s
    EXPECT_TRUE(std::isinf(minimumTraversalTime(0.0, 0.0, lim)));
}
