// Paths that reverse (PathNode::reverse; docs/timing.md, "Reversing"). Oracles independent of the
// library's timing: the bang-bang minimum time in closed form, paths built on exact circles (so that
// dtheta/dt = v kappa can be checked row by row), and a 1 ms simulation of the exact car rectangle
// against the obstacle's true disk with the motion rebuilt here from the timestamps and the dwell.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TimingTestSupport.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/TimingVerifier.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    constexpr double REVERSE_SPEED = 1.5;

    VehicleParams reversingVehicle()
    {
        VehicleParams v = testVehicle(); // 3 m/s forward, 1 m/s^2, 4 m x 1.8 m
        v.maxReverseSpeed = REVERSE_SPEED;
        return v;
    }

    /**
     * Appends a stretch of \e length (nodes \e spacing apart) on a circle of steering curvature \e kappa
     * (0: straight), driven backwards when \e reverse: the body heading turns by +-kappa per metre and the
     * position moves along or against it. Exact node poses (no integration).
     */
    void appendStretch(GeometricPath &path, double length, double spacing, double kappa, bool reverse)
    {
        if (path.empty())
            path.push_back(PathNode{});
        const PathNode from = path.back();
        path.back().reverse = reverse; // the stretch from this node on is driven this way
        const double d = reverse ? -1.0 : 1.0, th0 = from.pose.theta;
        const int steps = static_cast<int>(std::lround(length / spacing));
        for (int k = 1; k <= steps; ++k)
        {
            const double u = length * k / steps;
            PathNode node;
            node.s = from.s + u;
            node.kappa = kappa;
            node.reverse = reverse;
            const double th = th0 + d * kappa * u;
            if (kappa == 0.0)
                node.pose = {from.pose.x + d * u * std::cos(th0), from.pose.y + d * u * std::sin(th0), th0};
            else
                node.pose = {from.pose.x + (std::sin(th) - std::sin(th0)) / kappa,
                             from.pose.y + (std::cos(th0) - std::cos(th)) / kappa, th};
            path.push_back(node);
        }
    }

    /** Closed form: fastest time over \e length from rest to rest with |a| <= a, v <= vmax (bang-bang). */
    double restToRestTime(double length, double vmax, double a)
    {
        if (vmax * vmax / a >= length) // triangular: accelerate half way, brake the other half
            return 2.0 * std::sqrt(length / a);
        return 2.0 * vmax / a + (length - vmax * vmax / a) / vmax;
    }

    std::vector<std::size_t> cuspsOf(const GeometricPath &path)
    {
        std::vector<std::size_t> out;
        for (std::size_t k = 1; k + 1 < path.size(); ++k)
            if (path[k].reverse != path[k - 1].reverse)
                out.push_back(k);
        return out;
    }

    /**
     * Pose at \e time of a timing, rebuilt from its timestamps and speeds (not from the library's rows):
     * before t_0 at node 0; at a cusp k the car stands from t_k for \e dwell, then drives segment k.
     */
    Pose2 poseAt(const GeometricPath &path, const TimingResult &res, double dwell, double time)
    {
        const std::vector<double> &t = res.timestamps, &v = res.speeds;
        const PathGeometry g = linearPathGeometry(path);
        std::size_t i = 0;
        while (i + 2 < t.size() && time > t[i + 1])
            ++i;
        const bool cusp = i > 0 && path[i].reverse != path[i - 1].reverse;
        const double wait = cusp ? dwell : 0.0;
        const SegmentMotion m{path[i + 1].s - path[i].s, t[i + 1] - t[i] - wait, v[i], v[i + 1]};
        return g(path[i].s + m.distanceAt(std::clamp(time - t[i] - wait, 0.0, m.dt))).pose;
    }

    /** First time (1 ms steps) at which the exact car rectangle meets an obstacle's true disk, if any. */
    std::optional<double> firstHit(const GeometricPath &path, const TimingResult &res, double dwell,
                                   const ObstacleList &obstacles, const VehicleParams &car)
    {
        for (double time = res.startTime; time <= res.timestamps.back() + 1e-12; time += 1e-3)
            for (const auto &o : obstacles)
                if (carMeetsObstacle(poseAt(path, res, dwell, time), car, *o, time))
                    return time;
        return std::nullopt;
    }

    /**
     * What every reversing result must show in its rows: the library's own trajectory check, v >= 0 on
     * forward stretches and <= 0 on reversed ones within the direction's limit, the position moving with
     * the sign of v along the body heading, and at every cusp v = 0 exactly at its node's pose for at
     * least \e dwell, rows at most 0.1 s and 0.1 m apart there too.
     */
    void expectSignedRows(const GeometricPath &path, const TimingResult &res, const VehicleParams &car, double dwell)
    {
        ASSERT_TRUE(res.ok()) << toString(res.status) << ": " << res.message;
        const Trajectory &rows = res.trajectory;
        const TimingCheck check = verifyTrajectory(rows, car);
        EXPECT_TRUE(check.ok) << check.reason;
        const std::vector<std::size_t> cusps = cuspsOf(path);
        for (std::size_t k : cusps)
            EXPECT_EQ(res.speeds[k], 0.0) << "cusp " << k;
        // Per row: the stretch it belongs to, by its arc length and time.
        for (std::size_t r = 0; r < rows.size(); ++r)
        {
            const TrajectorySample &row = rows[r];
            std::size_t i = 0;
            while (i + 2 < path.size() && row.t >= res.timestamps[i + 1])
                ++i;
            const bool reverse = path[i].reverse;
            if (reverse)
            {
                EXPECT_LE(row.v, 0.0) << "row " << r;
                EXPECT_GE(row.v, -car.maxReverseSpeed - 1e-9) << "row " << r;
            }
            else
            {
                EXPECT_GE(row.v, 0.0) << "row " << r;
                EXPECT_LE(row.v, car.maxSpeed + 1e-9) << "row " << r;
            }
            if (r == 0)
                continue;
            const TrajectorySample &a = rows[r - 1];
            EXPECT_LE(row.t - a.t, 0.1 + 1e-9) << "row " << r;
            EXPECT_LE(row.s - a.s, 0.1 + 1e-9) << "row " << r;
            EXPECT_GE(row.s - a.s, 0.0) << "row " << r;
            // The position advances by the signed speed along the body heading (a chord of the motion).
            const double along = (row.x - a.x) * std::cos(a.theta) + (row.y - a.y) * std::sin(a.theta);
            const double signedDistance = (a.v + row.v < 0.0 ? -1.0 : 1.0) * (row.s - a.s);
            EXPECT_NEAR(along, signedDistance, 1e-3) << "row " << r;
        }
        for (std::size_t k : cusps)
        {
            const double arrive = res.timestamps[k];
            double standing = 0.0;
            for (std::size_t r = 1; r < rows.size(); ++r)
                if (rows[r - 1].t >= arrive - 1e-12 && rows[r - 1].v == 0.0 && rows[r].v == 0.0)
                {
                    EXPECT_EQ(rows[r].s, path[k].s - path.front().s);
                    EXPECT_NEAR(rows[r].x, path[k].pose.x, 1e-12);
                    EXPECT_NEAR(rows[r].y, path[k].pose.y, 1e-12);
                    standing += rows[r].t - rows[r - 1].t;
                }
                else if (rows[r - 1].t >= arrive)
                    break;
            EXPECT_GE(standing, dwell - 1e-9) << "cusp " << k;
        }
    }

    /** The timing with a (nearly) time-only objective: optimal, within 2 % of \e tMin, never below it. */
    TimingResult nearMinimumTime(const GeometricPath &path, const VehicleParams &car, double tMin)
    {
        TimingOptions timeOnly;
        timeOnly.accelerationWeightScale = 1e-4;
        const TimingResult fast = TimingPlanner(car, timeOnly).plan(path, {}, {});
        EXPECT_EQ(fast.status, TimingStatus::Optimal) << fast.message;
        EXPECT_NEAR(fast.minimumTime, tMin, 1e-9);
        if (fast.ok())
        {
            EXPECT_GE(fast.timestamps.back(), tMin - 1e-9);
            EXPECT_LE(fast.timestamps.back(), 1.02 * tMin);
        }
        expectSignedRows(path, fast, car, DEFAULT_CUSP_DWELL);
        return fast;
    }
} // namespace

// Forward 10 m, then backwards 5 m (straight, heading 0 throughout). Closed form: forward
// accelerate 3 s, cruise 1/3 s at 3 m/s, brake 3 s; dwell 0.5 s; backwards accelerate 1.5 s,
// cruise 2.75 m at 1.5 m/s, brake 1.5 s: 6.3333 + 0.5 + 4.8333 = 11.6667 s.
TEST(ReversingTiming, ForwardThenBackIsTimedAtTheClosedFormMinimum)
{
    const VehicleParams car = reversingVehicle();
    GeometricPath path;
    appendStretch(path, 10.0, 0.5, 0.0, false);
    appendStretch(path, 5.0, 0.5, 0.0, true);
    ASSERT_EQ(cuspsOf(path), std::vector<std::size_t>{20});
    EXPECT_DOUBLE_EQ(path.back().pose.x, 5.0);
    const double dwell = DEFAULT_CUSP_DWELL;
    const double tMin = restToRestTime(10.0, car.maxSpeed, car.maxAccel) + dwell +
                        restToRestTime(5.0, car.maxReverseSpeed, car.maxAccel);
    ASSERT_NEAR(tMin, 6.0 + 1.0 / 3.0 + 0.5 + 3.0 + 2.75 / 1.5, 1e-12);

    const TimingResult fast = nearMinimumTime(path, car, tMin);
    // It does use the reverse limit: the reversed stretch peaks near 1.5 m/s, not above.
    double slowest = 0.0;
    for (const TrajectorySample &row : fast.trajectory)
        slowest = std::min(slowest, row.v);
    EXPECT_LT(slowest, -0.9 * REVERSE_SPEED);

    // The paper's weights trade time for gentler acceleration: the optimum costs no more than the
    // near-minimum-time timing above (feasible, so an upper bound), within 10 % of the minimum time; the
    // chain solver finds the same cost.
    const TimingResult res = TimingPlanner(car).plan(path, {}, {});
    ASSERT_EQ(res.status, TimingStatus::Optimal) << res.message;
    TimingProblemData data;
    ASSERT_EQ(TimingPlanner(car).buildProblem(path, {}, {}, {}, data), "");
    ASSERT_TRUE(verifyTiming(data, fast.timestamps, fast.speeds).ok);
    EXPECT_LE(res.cost, timingCost(data, fast.timestamps, fast.speeds));
    EXPECT_LE(res.timestamps.back(), 1.10 * tMin);
    expectSignedRows(path, res, car, dwell);
    TimingOptions chain;
    chain.optimizer.solver = SubproblemSolver::ChainLevenbergMarquardt;
    const TimingResult viaChain = TimingPlanner(car, chain).plan(path, {}, {});
    ASSERT_EQ(viaChain.status, TimingStatus::Optimal) << viaChain.message;
    EXPECT_NEAR(viaChain.cost, res.cost, 1e-6 * res.cost);
    expectSignedRows(path, viaChain, car, dwell);

    // The search alone (optimisation off) is a verified timing of its own, with the same rows' promises.
    TimingOptions searchOnly;
    searchOnly.optimize = false;
    const TimingResult searched = TimingPlanner(car, searchOnly).plan(path, {}, {});
    ASSERT_EQ(searched.status, TimingStatus::FeasibleFallback) << searched.message;
    EXPECT_EQ(searched.timestamps, searched.searchTimestamps);
    expectSignedRows(path, searched, car, dwell);

    // The dwell is the named option: 2 s instead of 0.5 s costs exactly 1.5 s more at the minimum.
    TimingOptions longDwell;
    longDwell.accelerationWeightScale = 1e-4;
    longDwell.cuspDwell = 2.0;
    const TimingResult slow = TimingPlanner(car, longDwell).plan(path, {}, {});
    ASSERT_EQ(slow.status, TimingStatus::Optimal) << slow.message;
    EXPECT_NEAR(slow.minimumTime, tMin + 1.5, 1e-9);
    expectSignedRows(path, slow, car, 2.0);
}

// Forward 6 m, back 3 m, forward 4 m, all on one circle of steering curvature 0.2 1/m: two cusps, the
// heading turning with v kappa in both directions, the steering's curvature keeping its sign.
TEST(ReversingTiming, TwoCuspsOnACircle)
{
    const VehicleParams car = reversingVehicle();
    const double k = 0.2;
    GeometricPath path;
    appendStretch(path, 6.0, 0.5, k, false);
    appendStretch(path, 3.0, 0.5, k, true);
    appendStretch(path, 4.0, 0.5, k, false);
    path.front().kappa = k;
    ASSERT_EQ(cuspsOf(path), (std::vector<std::size_t>{12, 18}));
    EXPECT_NEAR(path.back().pose.theta, k * (6.0 - 3.0 + 4.0), 1e-12);

    const double dwell = DEFAULT_CUSP_DWELL;
    const double tMin = restToRestTime(6.0, car.maxSpeed, car.maxAccel) +
                        restToRestTime(3.0, car.maxReverseSpeed, car.maxAccel) +
                        restToRestTime(4.0, car.maxSpeed, car.maxAccel) + 2.0 * dwell;
    const TimingResult fast = nearMinimumTime(path, car, tMin);
    const TimingResult res = TimingPlanner(car).plan(path, {}, {});
    ASSERT_EQ(res.status, TimingStatus::Optimal) << res.message;
    EXPECT_LE(res.timestamps.back(), 1.10 * tMin);
    expectSignedRows(path, res, car, dwell);
    for (const TrajectorySample &row : res.trajectory)
        EXPECT_DOUBLE_EQ(row.kappa, k);
    // The independent verifier accepts both, and rejects a timing whose cusp speed is not 0 or whose
    // dwell is cut; the paper's weights cost no more than the near-minimum-time timing.
    TimingProblemData data;
    ASSERT_EQ(TimingPlanner(car).buildProblem(path, {}, {}, {}, data), "");
    ASSERT_TRUE(verifyTiming(data, fast.timestamps, fast.speeds).ok);
    EXPECT_LE(res.cost, timingCost(data, fast.timestamps, fast.speeds));
    EXPECT_TRUE(verifyTiming(data, res.timestamps, res.speeds).ok);
    std::vector<double> moving = res.speeds;
    moving[12] = 0.05;
    EXPECT_NE(verifyTiming(data, res.timestamps, moving).reason.find("cusp"), std::string::npos);
    std::vector<double> early = res.timestamps;
    for (std::size_t i = 13; i < early.size(); ++i) // the segment after cusp 12 starts 0.4 s after arrival
        early[i] -= res.timestamps[13] - res.timestamps[12] - 0.4 * dwell;
    EXPECT_FALSE(verifyTiming(data, early, res.speeds).ok);
}

// A disk crosses the reversed stretch while the car would be backing through: the unobstructed timing
// meets it (control); the timed result yields to it, stays clear of the exact rectangle every 1 ms and
// arrives later.
TEST(ReversingTiming, YieldsToAnObstacleCrossingTheReversedStretch)
{
    const VehicleParams car = reversingVehicle();
    GeometricPath path;
    appendStretch(path, 10.0, 0.5, 0.0, false);
    appendStretch(path, 5.0, 0.5, 0.0, true);
    const TimingResult free = TimingPlanner(car).plan(path, {}, {});
    ASSERT_EQ(free.status, TimingStatus::Optimal) << free.message;
    // When the unobstructed car backs through x = 7 m (the rear half of the reversed stretch).
    double tAt7 = 0.0;
    for (const TrajectorySample &row : free.trajectory)
        if (row.v < 0.0 && row.x >= 7.0)
            tAt7 = row.t;
    ASSERT_GT(tAt7, free.timestamps[20] + DEFAULT_CUSP_DWELL);
    // A 0.4 m disk crossing x = 7 m (node 14) at 1 m/s, on the line at that moment: far from the forward pass.
    const ObstacleList atSeven{crossingObstacle(path, 14, tAt7, 1.0, ObstacleShape::disk(0.4))};
    ASSERT_DOUBLE_EQ(path[14].pose.x, 7.0);
    ASSERT_TRUE(firstHit(path, free, DEFAULT_CUSP_DWELL, atSeven, car)) << "the control must collide";

    const TimingResult res = TimingPlanner(car).plan(path, {}, atSeven);
    ASSERT_TRUE(res.ok()) << toString(res.status) << ": " << res.message;
    const auto hit = firstHit(path, res, DEFAULT_CUSP_DWELL, atSeven, car);
    EXPECT_FALSE(hit) << "collision at t = " << *hit;
    EXPECT_GT(res.timestamps.back(), free.timestamps.back() + 0.1);
    expectSignedRows(path, res, car, DEFAULT_CUSP_DWELL);
    // The rows alone are collision-free too (the file's promise): every row against the true disk.
    for (const TrajectorySample &row : res.trajectory)
        EXPECT_FALSE(carMeetsObstacle({row.x, row.y, row.theta}, car, *atSeven[0], row.t)) << "row at " << row.t;
}

// The independent trajectory check: a speed that changes sign between two rows without a row at rest is
// rejected; the same rows with a stop between them pass (control). A forward-only vehicle never backs.
TEST(ReversingTiming, TrajectoryCheckRejectsASignChangeWithoutStopping)
{
    VehicleParams car = reversingVehicle();
    auto rows = [](const std::vector<double> &speeds)
    {
        Trajectory out;
        double t = 0.0, s = 0.0, x = 0.0;
        for (std::size_t k = 0; k < speeds.size(); ++k)
        {
            if (k > 0)
            {
                const double mean = 0.5 * (speeds[k] + speeds[k - 1]);
                t += 0.05;
                s += std::abs(mean) * 0.05;
                x += mean * 0.05;
            }
            const double a = k == 0 ? 0.0 : (speeds[k] - speeds[k - 1]) / 0.05;
            out.push_back({t, x, 0.0, 0.0, 0.0, s, speeds[k], std::clamp(a, -1.0, 1.0)});
        }
        return out;
    };
    const TimingCheck flip = verifyTrajectory(rows({0.0, 0.02, 0.04, -0.01, -0.03}), car);
    EXPECT_FALSE(flip.ok);
    EXPECT_NE(flip.reason.find("sign"), std::string::npos) << flip.reason;
    const TimingCheck stop = verifyTrajectory(rows({0.0, 0.02, 0.04, 0.0, -0.03}), car);
    EXPECT_TRUE(stop.ok) << stop.reason;
    car.maxReverseSpeed = 0.0;
    const TimingCheck forwardOnly = verifyTrajectory(rows({0.0, 0.02, 0.04, 0.0, -0.03}), car);
    EXPECT_FALSE(forwardOnly.ok);
    EXPECT_NE(forwardOnly.reason.find("speed out of range"), std::string::npos) << forwardOnly.reason;
    // dtheta/dt = v kappa: a heading that turns the wrong way while backing is caught.
    car.maxReverseSpeed = REVERSE_SPEED;
    Trajectory turning = rows({0.0, -0.5, -1.0});
    for (TrajectorySample &row : turning)
    {
        row.kappa = 0.2;
        row.theta = 0.2 * row.s; // forward-style turn, but the car backs: it must be -0.2 s
    }
    EXPECT_FALSE(verifyTrajectory(turning, car).ok);
    for (TrajectorySample &row : turning)
        row.theta = -0.2 * row.s;
    EXPECT_TRUE(verifyTrajectory(turning, car).ok);
}

// Forward-only paths: the reversing settings change nothing (bitwise), a reversed segment needs a
// reverse speed, and the rows' speeds snap to [-max_reverse_speed, max_speed].
TEST(ReversingTiming, ForwardPathsAreUntouched)
{
    std::mt19937 rng(7);
    const GeometricPath path = randomPath(rng, 30);
    const ObstacleList obstacles = randomCrossings(rng, path, 3);
    const VehicleParams forwardOnly = testVehicle();
    const TimingResult before = TimingPlanner(forwardOnly).plan(path, {}, obstacles);
    ASSERT_TRUE(before.ok()) << before.message;
    TimingOptions otherDwell;
    otherDwell.cuspDwell = 3.0;
    const TimingResult after = TimingPlanner(reversingVehicle(), otherDwell).plan(path, {}, obstacles);
    ASSERT_EQ(after.status, before.status);
    EXPECT_EQ(after.timestamps, before.timestamps);
    EXPECT_EQ(after.speeds, before.speeds);
    ASSERT_EQ(after.trajectory.size(), before.trajectory.size());
    for (std::size_t r = 0; r < after.trajectory.size(); ++r)
    {
        EXPECT_EQ(after.trajectory[r].v, before.trajectory[r].v);
        EXPECT_EQ(after.trajectory[r].x, before.trajectory[r].x);
        EXPECT_GE(after.trajectory[r].v, 0.0);
    }

    GeometricPath backwards;
    appendStretch(backwards, 5.0, 0.5, 0.0, true);
    const TimingResult refused = TimingPlanner(forwardOnly).plan(backwards, {}, {});
    EXPECT_EQ(refused.status, TimingStatus::InvalidInput);
    EXPECT_NE(refused.message.find("max reverse speed is 0"), std::string::npos) << refused.message;
    const TimingResult backs = TimingPlanner(reversingVehicle()).plan(backwards, {0.0, 1.0, 0.0}, {});
    ASSERT_EQ(backs.status, TimingStatus::Optimal) << backs.message;
    EXPECT_EQ(backs.trajectory.front().v, -1.0); // the start speed is along the first (reversed) stretch
    EXPECT_EQ(TimingPlanner(reversingVehicle()).plan(backwards, {0.0, 2.0, 0.0}, {}).status,
              TimingStatus::InvalidInput); // above the reverse limit
    // A moving start that cannot stop at the first cusp: blocked there, and the message says so.
    GeometricPath shortForward;
    appendStretch(shortForward, 2.0, 0.5, 0.0, false);
    appendStretch(shortForward, 2.0, 0.5, 0.0, true);
    const TimingResult overrun = TimingPlanner(reversingVehicle()).plan(shortForward, {0.0, 2.5, 0.0}, {});
    EXPECT_EQ(overrun.status, TimingStatus::NoSafeTiming);
    EXPECT_EQ(overrun.blockingNode, 4); // 2.5 m/s needs 3.125 m to stop, the cusp is 2 m ahead
    EXPECT_NE(overrun.message.find("first cusp"), std::string::npos) << overrun.message;
    EXPECT_EQ(TimingPlanner(reversingVehicle()).plan(shortForward, {0.0, 1.2, 0.0}, {}).status,
              TimingStatus::Optimal); // 0.72 m to stop: it fits

    Trajectory rounding{{0.0, 0, 0, 0, 0, 0, -REVERSE_SPEED * (1.0 + 1e-12), 0.0}, {0.1, 0, 0, 0, 0, 0, -1e-17, 0.0}};
    snapRoundingToLimits(rounding, reversingVehicle());
    EXPECT_EQ(rounding[0].v, -REVERSE_SPEED);
    EXPECT_EQ(rounding[1].v, -1e-17); // inside the range: unchanged
    snapRoundingToLimits(rounding, forwardOnly);
    EXPECT_EQ(rounding[1].v, 0.0); // a forward-only vehicle's rounding below 0
}

// Seeded random reversing paths (forward, back, forward on one circle of random curvature, random
// stretch lengths) with two random crossings each (disks, boxes, uncertain pedestrians): every returned
// timing verifies, keeps its rows' promises, and is collision-free in the 1 ms exact-rectangle simulation.
TEST(ReversingTiming, RandomReversingInstancesStaySafe)
{
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> length(3.0, 8.0), curvature(-0.2, 0.2);
    const VehicleParams car = reversingVehicle();
    int timed = 0;
    for (int instance = 0; instance < 24; ++instance)
    {
        const double k = instance % 4 == 0 ? 0.0 : curvature(rng);
        GeometricPath path;
        appendStretch(path, length(rng), 0.5, k, false);
        appendStretch(path, length(rng), 0.5, k, true);
        appendStretch(path, length(rng), 0.5, k, false);
        path.front().kappa = k;
        const ObstacleList obstacles = randomCrossings(rng, path, 2, 10, 2.0, 12.0);
        const TimingResult res = TimingPlanner(car).plan(path, {}, obstacles);
        const std::string label = "instance " + std::to_string(instance);
        ASSERT_TRUE(res.ok() || res.status == TimingStatus::NoSafeTiming) << label << ": " << res.message;
        if (!res.ok())
            continue;
        ++timed;
        TimingProblemData data;
        ASSERT_EQ(TimingPlanner(car).buildProblem(path, {}, obstacles, {}, data), "") << label;
        EXPECT_TRUE(verifyTiming(data, res.timestamps, res.speeds).ok) << label;
        expectSignedRows(path, res, car, DEFAULT_CUSP_DWELL);
        const auto hit = firstHit(path, res, DEFAULT_CUSP_DWELL, obstacles, car);
        EXPECT_FALSE(hit) << label << ": collision at t = " << *hit;
    }
    // Measured 10 of 24: the reversed stretch retraces the forward one, so the crossings block both;
    // each untimed one is also untimed on the same poses with every flag forward (no cusp, no dwell).
    EXPECT_GE(timed, 8);
}
