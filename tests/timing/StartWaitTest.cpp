// A car at rest may wait at its start pose before the first segment (docs/timing.md, "Waiting at the
// start"). Oracles independent of the library's circle covers: the exact car rectangle against the
// obstacles' true shapes every 1 ms, windows computed by hand from the geometry, and the planner with
// the wait switched off (the search before the wait existed).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TimingTestSupport.h"
#include "lastmile/timing/LayeredIntervalSearch.h"
#include "lastmile/timing/TimingCosts.h"
#include "lastmile/timing/TimingOptimizer.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/TimingVerifier.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    /**
     * Dense 1 ms simulation from the start time to the arrival: the car stands at node 0 until
     * timestamps[0] (the departure), then follows the segment motions; the exact rectangle must not
     * meet any obstacle, and speed and acceleration stay within the limits (up to 1e-6).
     */
    void expectSafeAndWithinLimits(const GeometricPath &path, const TimingResult &res, const ObstacleList &obstacles,
                                   const VehicleParams &car, const std::string &label)
    {
        ASSERT_TRUE(res.ok()) << label;
        ASSERT_EQ(res.timestamps.size(), path.size()) << label;
        ASSERT_FALSE(res.trajectory.empty()) << label;
        EXPECT_EQ(res.trajectory.front().t, res.startTime) << label;
        EXPECT_EQ(res.departureTime, res.timestamps.front()) << label;
        EXPECT_GE(res.departureTime, res.startTime) << label;
        const std::vector<double> &t = res.timestamps;
        const auto hit = firstCollision(path, res, obstacles, car, 1e-3);
        ASSERT_FALSE(hit) << label << ": collision with obstacle " << hit->obstacle << " at t = " << hit->time
                          << " (departure " << res.departureTime << ")";
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            const SegmentMotion m{path[i + 1].s - path[i].s, t[i + 1] - t[i], res.speeds[i], res.speeds[i + 1]};
            ASSERT_GT(m.dt, 0.0) << label;
            for (double tau = 0.0; tau <= m.dt; tau += 1e-3)
            {
                ASSERT_GE(m.speedAt(tau), -1e-6) << label << " segment " << i;
                ASSERT_LE(m.speedAt(tau), car.maxSpeed + 1e-6) << label << " segment " << i;
                ASSERT_LE(std::abs(m.accelerationAt(tau)), car.maxAccel + 1e-6) << label << " segment " << i;
            }
        }
        // The dense output: rest rows at the start pose until the departure, then the motion.
        for (const TrajectorySample &row : res.trajectory)
        {
            ASSERT_GE(row.v, -1e-6) << label;
            ASSERT_LE(row.v, car.maxSpeed + 1e-6) << label;
            ASSERT_LE(std::abs(row.a), car.maxAccel + 1e-6) << label;
            if (row.t < res.departureTime)
            {
                ASSERT_EQ(row.s, 0.0) << label;
                ASSERT_EQ(row.v, 0.0) << label;
                ASSERT_NEAR(row.x, path.front().pose.x, 1e-12) << label;
                ASSERT_NEAR(row.y, path.front().pose.y, 1e-12) << label;
            }
        }
        for (std::size_t k = 1; k < res.trajectory.size(); ++k)
            ASSERT_LE(res.trajectory[k].t - res.trajectory[k - 1].t, 0.1 + 1e-9) << label;
    }

    /** Half the car's length and width: the exact rectangle of the 4 m x 1.8 m test vehicle. */
    constexpr double HALF_LENGTH = 2.0, HALF_WIDTH = 0.9;
} // namespace

// A disk crosses the first segment (not the start pose) shortly after the start: before the wait
// existed this was NoSafeTiming (blocking node 1; checked on the code at ddaeeb9). Now the car stands
// until the disk has left the swept first segment, then drives.
TEST(StartWait, WaitsForADiskCrossingTheFirstSegment)
{
    const VehicleParams car = testVehicle();
    ASSERT_EQ(car.length, 2.0 * HALF_LENGTH);
    ASSERT_EQ(car.width, 2.0 * HALF_WIDTH);
    const GeometricPath path = straightPath(21, 1.0);
    // Crossing the path at x = 3 m (node 3) at tc = 2 s with 1 m/s, radius 0.3 m.
    const double xc = 3.0, tc = 2.0, u = 1.0, r = 0.3;
    const ObstacleList obstacles{crossingObstacle(path, 3, tc, u, ObstacleShape::disk(r))};
    // By hand: the car rectangle swept over segment 0 (centre x in [0, 1]) is x in [-2, 3], |y| <= 0.9;
    // the disk centre at x = 3 overlaps it while |y| <= 0.9 + r, i.e. until tc + (0.9 + r) / u = 3.2 s.
    // The start pose's rectangle ends at x = 2, 1 m away from the disk's line: it is never hit.
    const double sweptEnd = tc + (HALF_WIDTH + r) / u;
    ASSERT_GT(xc - r, HALF_LENGTH);

    const TimingResult res = TimingPlanner(car).plan(path, {}, obstacles);
    ASSERT_TRUE(res.status == TimingStatus::Optimal || res.status == TimingStatus::FeasibleFallback)
        << toString(res.status) << ": " << res.message;
    EXPECT_GE(res.departureTime, sweptEnd);
    EXPECT_LT(res.departureTime, sweptEnd + 1.0); // it does not wait much longer than it must
    EXPECT_EQ(res.startTime, 0.0);
    expectSafeAndWithinLimits(path, res, obstacles, car, "crossing disk");
    // Only the feature makes it feasible: without the wait (the search before it) nothing is found.
    TimingOptions noWait;
    noWait.search.waitAtStart = false;
    const TimingResult before = TimingPlanner(car, noWait).plan(path, {}, obstacles);
    EXPECT_EQ(before.status, TimingStatus::NoSafeTiming) << before.message;
    // The opt-in chain solver handles the variable departure too, and finds the same optimum.
    TimingOptions chain;
    chain.optimizer.solver = SubproblemSolver::ChainLevenbergMarquardt;
    const TimingResult viaChain = TimingPlanner(car, chain).plan(path, {}, obstacles);
    ASSERT_EQ(viaChain.status, res.status) << viaChain.message;
    EXPECT_NEAR(viaChain.cost, res.cost, 1e-6 * res.cost);
    EXPECT_NEAR(viaChain.departureTime, res.departureTime, 1e-4);
    expectSafeAndWithinLimits(path, viaChain, obstacles, car, "crossing disk, chain solver");
    // The time cost counts the wait: it runs from the start time, not from the departure.
    EXPECT_GT(res.timestamps.back() - res.startTime, res.minimumTime + res.departureTime - 1e-9);
}

// The start pose itself in collision at the start time: no wait helps (blocking node 0, the message
// as before). An obstacle that reaches the start pose during the would-be wait cuts it short: the car
// never departs after the start pose's safe interval ends.
TEST(StartWait, TheStartPoseBoundsTheWait)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    const GeometricPath path = straightPath(21, 1.0);
    const ObstacleList onStart{
        std::make_shared<ScriptedObstaclePrediction>(makeObstacle(ObstacleShape::disk(1.0), {{0.0, {0.0, 0.0, 0.0}}}))};
    const TimingResult parked = planner.plan(path, {}, onStart);
    ASSERT_EQ(parked.status, TimingStatus::NoSafeTiming);
    EXPECT_EQ(parked.blockingNode, 0);
    EXPECT_NE(parked.message.find("the start pose is in collision at the start time"), std::string::npos)
        << parked.message;
    EXPECT_TRUE(parked.trajectory.empty());

    // The disk of the first test blocks segment 0 until 3.2 s (by hand, see there). A second disk
    // (r = 0.3 m, 3 m/s) crosses the start pose's rectangle at x = -1 m at time tb: it overlaps it while
    // |y| <= 0.9 + 0.3, i.e. during [tb - 0.4, tb + 0.4].
    const double sweptEnd = 2.0 + (HALF_WIDTH + 0.3) / 1.0;
    const auto ahead = crossingObstacle(path, 3, 2.0, 1.0, ObstacleShape::disk(0.3));
    auto behind = [&](double tb)
    {
        const double y0 = -12.0;
        return std::make_shared<ScriptedObstaclePrediction>(makeObstacle(
            ObstacleShape::disk(0.3), {{tb + y0 / 3.0, {-1.0, y0, M_PI / 2}}, {tb - y0 / 3.0, {-1.0, -y0, M_PI / 2}}}));
    };
    // Hit at [1.6, 2.4] s, before segment 0 opens: the start pose's interval ends before any departure.
    // (Segment 0 is free for a moment at the start, too short to drive it: blocking node 1.)
    const ObstacleList early{ahead, behind(2.0)};
    const TimingResult cut = planner.plan(path, {}, early);
    ASSERT_EQ(cut.status, TimingStatus::NoSafeTiming) << cut.message;
    EXPECT_EQ(cut.blockingNode, 1) << cut.message;
    ASSERT_TRUE(planner.plan(path, {}, {ahead}).ok()); // the wait alone would have done it
    // Hit at [5.6, 6.4] s: the car leaves after 3.2 s and before 5.6 s, and is gone when the disk comes.
    const double tb = 6.0, hit = tb - 0.4;
    const ObstacleList late{ahead, behind(tb)};
    const TimingResult ok = planner.plan(path, {}, late);
    ASSERT_TRUE(ok.ok()) << ok.message;
    EXPECT_GE(ok.departureTime, sweptEnd);
    EXPECT_LE(ok.departureTime, hit);
    expectSafeAndWithinLimits(path, ok, late, car, "late hit");

    // The verifier rejects a wait beyond the start pose's interval and a wait of a moving car.
    TimingProblemData data;
    ASSERT_TRUE(planner.buildProblem(path, {}, late, {}, data).empty());
    ASSERT_FALSE(data.startPoseSafe.empty());
    EXPECT_LE(data.latestDeparture(), hit);
    EXPECT_TRUE(verifyTiming(data, ok.timestamps, ok.speeds).ok);
    std::vector<double> shifted = ok.timestamps;
    const double delay = data.latestDeparture() + 0.05 - shifted.front();
    for (double &x : shifted)
        x += delay;
    const TimingCheck tooLate = verifyTiming(data, shifted, ok.speeds);
    EXPECT_FALSE(tooLate.ok);
    EXPECT_NE(tooLate.reason.find("start pose"), std::string::npos) << tooLate.reason;
    TimingProblemData movingData = data;
    movingData.startSpeed = 0.5;
    std::vector<double> v = ok.speeds;
    v.front() = 0.5;
    EXPECT_FALSE(verifyTiming(movingData, ok.timestamps, v).ok);
}

// A moving car cannot stop instantly: it never waits at the start (departure = start time), whatever
// blocks its first segment.
TEST(StartWait, AMovingStartNeverWaits)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    const GeometricPath path = straightPath(21, 1.0);
    StartMotion start;
    start.time = 1.5;
    start.speed = 0.5;
    // The first test's disk, shifted by the start time: it blocks the first segment shortly after the start.
    const ObstacleList obstacles{crossingObstacle(path, 3, 3.5, 1.0, ObstacleShape::disk(0.3))};
    const TimingResult blocked = planner.plan(path, start, obstacles);
    EXPECT_EQ(blocked.status, TimingStatus::NoSafeTiming) << blocked.message;
    EXPECT_EQ(blocked.departureTime, start.time);
    // At rest the same case is timed with a wait.
    StartMotion rest = start;
    rest.speed = 0.0;
    const TimingResult waited = planner.plan(path, rest, obstacles);
    ASSERT_TRUE(waited.ok()) << waited.message;
    EXPECT_GT(waited.departureTime, rest.time);
    expectSafeAndWithinLimits(path, waited, obstacles, car, "shifted start");
    // Random moving starts with obstacles near the start: timed or not, never a wait.
    int timed = 0;
    for (unsigned seed = 0; seed < 60; ++seed)
    {
        std::mt19937 rng(7000 + seed);
        const GeometricPath p = randomPath(rng, 10 + static_cast<int>(seed % 3) * 5);
        const ObstacleList obs = randomCrossings(rng, p, 1 + static_cast<int>(seed % 3), 1, 0.3, 4.0);
        StartMotion s;
        s.speed = 0.3 + 0.2 * (seed % 5);
        const TimingResult res = planner.plan(p, s, obs);
        EXPECT_EQ(res.departureTime, s.time) << seed;
        if (!res.ok())
            continue;
        ++timed;
        EXPECT_EQ(res.timestamps.front(), s.time) << seed;
        expectSafeAndWithinLimits(p, res, obs, car, "moving seed " + std::to_string(seed));
    }
    EXPECT_GT(timed, 10);
}

// Property over seeded random instances with obstacles crossing the first few segments early, mostly
// at rest: every returned timing passes the 1 ms exact-geometry simulation and the limits, departs no
// earlier than the start, and no instance the search without the wait timed becomes NoSafeTiming.
TEST(StartWait, RandomInstancesStaySafeAndNothingTimedIsLost)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    TimingOptions noWaitOptions;
    noWaitOptions.search.waitAtStart = false;
    const TimingPlanner noWait(car, noWaitOptions);
    TimingOptions chainOptions;
    chainOptions.optimizer.solver = SubproblemSolver::ChainLevenbergMarquardt;
    const TimingPlanner chain(car, chainOptions);
    int instances = 0, timed = 0, waits = 0, rescued = 0, timedBefore = 0, chainCompared = 0;
    for (unsigned seed = 0; seed < 160; ++seed)
    {
        std::mt19937 rng(9100 + seed);
        const GeometricPath path = randomPath(rng, 8 + static_cast<int>(seed % 4) * 4);
        const ObstacleList obstacles = randomCrossings(rng, path, 1 + static_cast<int>(seed % 3), 1, 0.3, 4.0);
        StartMotion start;
        start.time = 0.25 * (seed % 3);
        start.speed = seed % 5 == 4 ? 0.6 : 0.0;
        const std::string label = "seed " + std::to_string(seed);
        ++instances;
        const TimingResult res = planner.plan(path, start, obstacles);
        const TimingResult before = noWait.plan(path, start, obstacles);
        timedBefore += before.ok() ? 1 : 0;
        if (before.ok())
        {
            EXPECT_TRUE(res.ok()) << label << ": timed without the wait, now " << res.message;
        }
        if (!res.ok())
            continue;
        ++timed;
        EXPECT_GE(res.departureTime, start.time) << label;
        if (start.speed > 0.0)
        {
            EXPECT_EQ(res.departureTime, start.time) << label;
        }
        if (res.departureTime > start.time)
            ++waits;
        if (!before.ok())
            ++rescued;
        expectSafeAndWithinLimits(path, res, obstacles, car, label);
        if (res.departureTime > start.time && res.status == TimingStatus::Optimal)
        {
            // Both subproblem solvers optimise the departure: the same optimum up to rounding.
            const TimingResult c = chain.plan(path, start, obstacles);
            ASSERT_TRUE(c.ok()) << label;
            expectSafeAndWithinLimits(path, c, obstacles, car, label + " (chain)");
            EXPECT_NEAR(c.cost, res.cost, 1e-5 * res.cost) << label;
            ++chainCompared;
        }
    }
    std::printf("[start wait] %d instances: %d timed (%d without the wait), %d wait at the start, %d rescued; "
                "chain solver compared on %d\n",
                instances, timed, timedBefore, waits, rescued, chainCompared);
    EXPECT_GE(instances, 100);
    EXPECT_GE(waits, 10); // the instances do exercise the wait
    EXPECT_GE(rescued, 1);
    EXPECT_GE(chainCompared, 5);
}

// The departure window's residual: its square is the two augmented-Lagrangian terms of
// lo <= t_0 <= hi, and its derivative matches central differences (v_0 has none).
TEST(StartWait, DepartureWindowResidualIsThePenaltyOfItsWindow)
{
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> time(-1.0, 6.0), mult(0.0, 2.0), penalty(0.5, 200.0), coin(0.0, 1.0);
    const double lo = 1.0, hi = 4.0;
    int checked = 0;
    for (int k = 0; k < 400; ++k)
    {
        AugmentedLagrangianState al;
        al.rho = penalty(rng);
        al.lambda = {5.0, coin(rng) < 0.5 ? 0.0 : mult(rng), coin(rng) < 0.5 ? 0.0 : mult(rng)};
        const DepartureWindowResidual residual(lo, hi, &al, 1);
        double x[2] = {time(rng), 0.0}, r = 0.0, jac[2] = {NAN, NAN};
        const double *parameters[1] = {x};
        double *jacobians[1] = {jac};
        ASSERT_TRUE(residual.Evaluate(parameters, &r, jacobians));
        const double p = std::max(0.0, lo - x[0] + al.lambda[1] / al.rho);
        const double q = std::max(0.0, x[0] - hi + al.lambda[2] / al.rho);
        EXPECT_NEAR(r * r, al.rho * (p * p + q * q), 1e-12 * (1.0 + r * r));
        EXPECT_EQ(jac[1], 0.0);
        const double h = 1e-6;
        // Central differences only away from the penalty's kinks.
        if (std::abs(lo + al.lambda[1] / al.rho - x[0]) < 10 * h ||
            std::abs(hi - al.lambda[2] / al.rho - x[0]) < 10 * h)
            continue;
        double up[2] = {x[0] + h, 0.0}, down[2] = {x[0] - h, 0.0}, ru = 0.0, rd = 0.0;
        const double *pu[1] = {up}, *pd[1] = {down};
        residual.Evaluate(pu, &ru, nullptr);
        residual.Evaluate(pd, &rd, nullptr);
        EXPECT_NEAR(jac[0], (ru - rd) / (2 * h), 1e-5 * (1.0 + std::abs(jac[0])));
        ++checked;
    }
    EXPECT_GT(checked, 300);
}
