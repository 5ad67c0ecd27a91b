// The segment motion model, its exact feasible durations and the minimum traversal time,
// against brute-force scans, finite differences and a fine time-stepping simulation.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/SegmentMotion.h"
#include "lastmile/timing/TimingCosts.h"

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

namespace
{
    /** A random segment (vmax 3, amax 1; the last segment every third trial), ds in [dsMin, dsMin + dsRange]. */
    SegmentResidualSpec randomSpec(std::mt19937 &rng, int trial, double dsMin, double dsRange, double weightMin)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        SegmentResidualSpec spec;
        spec.ds = dsMin + dsRange * u(rng);
        spec.accelWeight = weightMin + u(rng);
        spec.speedFloor = 1e-6;
        spec.maxSpeed = 3.0;
        spec.endMaxSpeed = trial % 4 == 1 ? 2.0 : 3.0; // every fourth: the next segment's limit is lower
        spec.maxAccel = 1.0;
        spec.windowLower = 1.0 + u(rng);
        spec.windowUpper = spec.windowLower + 2.0 * u(rng);
        spec.last = trial % 3 == 0;
        spec.startTime = 0.0;
        spec.timeWeight = 0.01 + u(rng);
        return spec;
    }
} // namespace

// The analytic Jacobian of the per-segment Ceres residual against central finite differences,
// with some penalties active and some not (kinks are avoided by skipping points next to them).
TEST(SegmentResidual, AnalyticJacobianMatchesFiniteDifferences)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const SegmentResidualSpec spec = randomSpec(rng, trial, 0.5, 1.0, 0.05);
        AugmentedLagrangianState al;
        al.rho = 0.5 + 50.0 * u(rng);
        al.lambda.assign(CONSTRAINTS_PER_SEGMENT, 0.0);
        for (double &l : al.lambda)
            l = u(rng) < 0.5 ? 0.0 : 2.0 * u(rng);
        const SegmentResidual residual(spec, &al, 0);
        const int rows = residual.num_residuals(), width = spec.last ? 1 : 2;
        ASSERT_EQ(rows, SegmentResidual::residualCount(spec.last));

        double b0[2] = {u(rng), 3.0 * u(rng)}, b1[2] = {b0[0] + 0.3 + 2.0 * u(rng), spec.last ? 0.0 : 3.0 * u(rng)};
        const double *params[2] = {b0, b1};
        std::vector<double> r(static_cast<std::size_t>(rows)), j0(static_cast<std::size_t>(2 * rows)),
            j1(static_cast<std::size_t>(width * rows));
        double *jac[2] = {j0.data(), j1.data()};
        ASSERT_TRUE(residual.Evaluate(params, r.data(), jac));

        // Central differences per parameter; skip when a penalty switches within the step.
        const double h = 1e-6;
        bool smooth = true;
        std::vector<std::vector<double>> fd;
        for (int block = 0; block < 2; ++block)
            for (int k = 0; k < (block == 0 ? 2 : width); ++k)
            {
                double *p = block == 0 ? b0 : b1;
                const double keep = p[k];
                std::vector<double> rp(r.size()), rm(r.size());
                p[k] = keep + h;
                ASSERT_TRUE(residual.Evaluate(params, rp.data(), nullptr));
                p[k] = keep - h;
                ASSERT_TRUE(residual.Evaluate(params, rm.data(), nullptr));
                p[k] = keep;
                std::vector<double> col(r.size());
                for (std::size_t q = 0; q < r.size(); ++q)
                {
                    col[q] = (rp[q] - rm[q]) / (2.0 * h);
                    // A penalty that is zero on one side only: its derivative jumps here.
                    if ((rp[q] == 0.0) != (rm[q] == 0.0))
                        smooth = false;
                }
                fd.push_back(col);
            }
        if (!smooth)
            continue;
        ++checked;
        for (int q = 0; q < rows; ++q)
        {
            const std::size_t qs = static_cast<std::size_t>(q);
            EXPECT_NEAR(j0[2 * qs], fd[0][qs], 1e-5 * (1.0 + std::abs(fd[0][qs]))) << "row " << q;
            EXPECT_NEAR(j0[2 * qs + 1], fd[1][qs], 1e-5 * (1.0 + std::abs(fd[1][qs]))) << "row " << q;
            for (int k = 0; k < width; ++k)
                EXPECT_NEAR(j1[static_cast<std::size_t>(width) * qs + static_cast<std::size_t>(k)],
                            fd[static_cast<std::size_t>(2 + k)][qs], 1e-5 * (1.0 + std::abs(fd[2 + k][qs])))
                    << "row " << q;
        }
    }
    EXPECT_GT(checked, 300);
}

// The squared residuals of one segment are exactly its share of the augmented-Lagrangian objective,
// computed here term by term (each constraint's own penalty, no pairing), also when both bounds of a
// pair are active (large multipliers).
TEST(SegmentResidual, SquaredResidualsAreTheAugmentedLagrangianTerms)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int bothActive = 0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const SegmentResidualSpec spec = randomSpec(rng, trial, 0.2, 2.0, 0.01);
        AugmentedLagrangianState al;
        al.rho = 0.2 + 20.0 * u(rng);
        al.lambda.assign(CONSTRAINTS_PER_SEGMENT, 0.0);
        for (double &l : al.lambda)
            l = u(rng) < 0.4 ? 0.0 : 40.0 * u(rng) * u(rng);
        const SegmentResidual residual(spec, &al, 0);
        const double t0 = u(rng), v0 = 3.0 * u(rng), t1 = t0 + 0.2 + 3.0 * u(rng), v1 = spec.last ? 0.0 : 3.0 * u(rng);
        const double b0[2] = {t0, v0}, b1[2] = {t1, v1};
        const double *params[2] = {b0, b1};
        std::vector<double> r(static_cast<std::size_t>(residual.num_residuals()));
        ASSERT_TRUE(residual.Evaluate(params, r.data(), nullptr));
        double sum = 0.0;
        for (double x : r)
            sum += x * x;

        // Independent: kinematics from SegmentMotion, constraints written out in multiplier order.
        const SegmentMotion m{spec.ds, t1 - t0, v0, v1};
        const double c = m.controlSpeed(), as = m.startAcceleration(), ae = m.endAcceleration();
        std::vector<double> g = {(spec.speedFloor - c) / spec.maxSpeed,
                                 (c - spec.maxSpeed) / spec.maxSpeed,
                                 as / spec.maxAccel - 1.0,
                                 -as / spec.maxAccel - 1.0,
                                 ae / spec.maxAccel - 1.0,
                                 -ae / spec.maxAccel - 1.0,
                                 spec.windowLower - t1,
                                 t1 - spec.windowUpper};
        if (!spec.last)
        {
            g.push_back((spec.speedFloor - v1) / spec.endMaxSpeed);
            g.push_back((v1 - spec.endMaxSpeed) / spec.endMaxSpeed);
        }
        double expected = spec.accelWeight * (as * as + ae * ae);
        for (std::size_t k = 0; k < g.size(); ++k)
        {
            const double shifted = std::max(0.0, g[k] + al.lambda[k] / al.rho);
            expected += al.rho * shifted * shifted;
        }
        for (std::size_t k = 0; k + 1 < g.size(); k += 2)
            if (g[k] + al.lambda[k] / al.rho > 0.0 && g[k + 1] + al.lambda[k + 1] / al.rho > 0.0)
                ++bothActive;
        if (spec.last)
            expected += 2.0 * spec.timeWeight * t1 * t1;
        EXPECT_NEAR(sum, expected, 1e-9 * (1.0 + expected)) << "trial " << trial;
    }
    EXPECT_GT(bothActive, 20); // the rare case is exercised too
}

// A segment that would reverse time is rejected, so Ceres never steps there.
TEST(SegmentResidual, RejectsNonPositiveDurations)
{
    SegmentResidualSpec spec;
    AugmentedLagrangianState al;
    al.lambda.assign(CONSTRAINTS_PER_SEGMENT, 0.0);
    const SegmentResidual residual(spec, &al, 0);
    double b0[2] = {1.0, 0.5}, b1[2] = {1.0, 0.5};
    const double *params[2] = {b0, b1};
    std::vector<double> r(static_cast<std::size_t>(residual.num_residuals()));
    EXPECT_FALSE(residual.Evaluate(params, r.data(), nullptr));
    b1[0] = 0.5;
    EXPECT_FALSE(residual.Evaluate(params, r.data(), nullptr));
}

// The residual keeps sqrt(rho) and 1 / rho of the last rho it saw: when the outer loop changes rho (or the
// multipliers), a residual that has evaluated before must give bitwise what a fresh one gives.
TEST(SegmentResidual, ChangingThePenaltyGivesWhatAFreshResidualGives)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial)
    {
        const SegmentResidualSpec spec = randomSpec(rng, trial, 0.5, 1.0, 0.05);
        AugmentedLagrangianState al;
        al.rho = 0.5 + 50.0 * u(rng);
        al.lambda.assign(CONSTRAINTS_PER_SEGMENT, 0.0);
        const SegmentResidual reused(spec, &al, 0);
        double b0[2] = {u(rng), 3.0 * u(rng)}, b1[2] = {b0[0] + 0.3 + 2.0 * u(rng), spec.last ? 0.0 : 3.0 * u(rng)};
        const double *params[2] = {b0, b1};
        const int rows = reused.num_residuals(), width = spec.last ? 1 : 2;
        std::vector<double> r(static_cast<std::size_t>(rows)), j0(static_cast<std::size_t>(2 * rows)),
            j1(static_cast<std::size_t>(width * rows));
        double *jac[2] = {j0.data(), j1.data()};
        ASSERT_TRUE(reused.Evaluate(params, r.data(), jac));
        // New penalty (every few trials the same one again, or +-0) and new multipliers.
        const double choices[4] = {al.rho, 0.0, -0.0, 0.5 + 50.0 * u(rng)};
        al.rho = choices[trial % 4 == 0 ? 0 : (trial % 7 == 0 ? 1 + trial % 2 : 3)];
        for (double &l : al.lambda)
            l = u(rng) < 0.5 ? 0.0 : 2.0 * u(rng);
        const SegmentResidual fresh(spec, &al, 0);
        std::vector<double> ra(r.size()), rb(r.size()), ja0(j0.size()), ja1(j1.size()), jb0(j0.size()), jb1(j1.size());
        double *jacA[2] = {ja0.data(), ja1.data()}, *jacB[2] = {jb0.data(), jb1.data()};
        ASSERT_TRUE(reused.Evaluate(params, ra.data(), jacA));
        ASSERT_TRUE(fresh.Evaluate(params, rb.data(), jacB));
        auto same = [](const std::vector<double> &a, const std::vector<double> &b)
        { return std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0; };
        EXPECT_TRUE(same(ra, rb) && same(ja0, jb0) && same(ja1, jb1)) << "trial " << trial << ", rho " << al.rho;
    }
}
