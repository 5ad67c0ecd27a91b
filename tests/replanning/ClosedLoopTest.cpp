// The replanning loop driven in the simulated closed loop on shipped dynamic scenarios, judged
// independently from the written run folder: trace.csv against the scenario's scripted obstacles by
// the TrajectoryJudge (tests/support). Also its corridor and occlusion-phantom geometry.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/TestTempDir.h"
#include "../sim/TraceFormat.h"
#include "TrajectoryJudge.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/replanning/MotionCorridor.h"
#include "lastmile/replanning/OcclusionPhantom.h"
#include "lastmile/timing/ScriptedObstaclePrediction.h"
#include "sim/RunFolder.h"
#include "sim/Simulator.h"

using namespace lastmile;
using test::expectTraceFormat;

namespace
{
    std::string scenarioFile(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/" + name + ".json";
    }

    /** The judge (tests/support) on a re-read trace: collision-free (exact footprint, proven between
        rows), the motion limits, continuity and the start; the goal only when \e atGoal. */
    std::string judgeTrace(const Scenario &sc, const Trajectory &trace, bool atGoal)
    {
        test::JudgeOptions options;
        options.checkGoal = atGoal;
        return test::firstTrajectoryViolation(sc, trace, options);
    }

    /** Runs the scenario, writes and re-reads the run folder, and judges it. Returns the re-read trace
        (and the simulation in \e result). */
    Trajectory runAndJudge(const std::string &name, std::uint64_t seed, const test::TempDir &dir,
                           const sim::SimulationConfig &config = sim::SimulationConfig(),
                           sim::SimulationResult *result = nullptr)
    {
        const Scenario sc = loadScenario(scenarioFile(name));
        const sim::SimulationResult res = sim::simulate(sc, config, seed);
        if (result)
            *result = res;
        EXPECT_TRUE(res.planned) << name << " seed " << seed << ": no first path";
        EXPECT_GT(res.cycles.size(), 10u) << name << " seed " << seed;
        const std::string folder = dir.file(name + "_" + std::to_string(seed));
        sim::writeRunFolder(folder, sc, res);

        const Trajectory trace = readTrajectoryCsv(folder + "/trace.csv");
        expectTraceFormat(trace, sc.vehicle);
        EXPECT_EQ(judgeTrace(sc, trace, true), "") << name << " seed " << seed;

        // Reached the goal (pose within tolerance, standing) or stopped: never moving at the end.
        const TrajectorySample &last = trace.back();
        const bool atGoal = std::hypot(last.x - sc.goal.pose.x, last.y - sc.goal.pose.y) <= sc.goal.positionTolerance &&
                            std::abs(angleDifference(last.theta, sc.goal.pose.theta)) <= sc.goal.headingTolerance;
        EXPECT_TRUE(atGoal) << name << " seed " << seed << " ends at (" << last.x << ", " << last.y << ")";
        EXPECT_EQ(last.v, 0.0);

        // metrics.json agrees with the independent judge.
        const nlohmann::json m = nlohmann::json::parse(readFile(folder + "/metrics.json"));
        for (const char *key :
             {"reached_goal", "collided", "total_time", "path_length", "min_clearance", "replans", "planning_ms_max"})
            EXPECT_TRUE(m.contains(key)) << key;
        EXPECT_FALSE(m["collided"].get<bool>());
        EXPECT_EQ(m["reached_goal"].get<bool>(), atGoal);
        EXPECT_NEAR(m["total_time"].get<double>(), last.t, 1e-9);
        EXPECT_NEAR(m["path_length"].get<double>(), last.s, 1e-9);
        EXPECT_NEAR(m["min_clearance"].get<double>(), test::minimumRowClearance(sc, trace), 1e-6);

        // obstacles.csv: the header, then one row per obstacle per trace row, on the script.
        std::ifstream obs(folder + "/obstacles.csv");
        std::string line;
        std::getline(obs, line);
        EXPECT_EQ(line, "t,id,x,y,theta");
        std::size_t rows = 0;
        while (std::getline(obs, line))
        {
            std::stringstream ss(line);
            std::string t, id, x, y, th;
            std::getline(ss, t, ',');
            std::getline(ss, id, ',');
            std::getline(ss, x, ',');
            std::getline(ss, y, ',');
            std::getline(ss, th, ',');
            const MovingObstacle &o = sc.movingObstacles[rows % sc.movingObstacles.size()];
            EXPECT_EQ(id, o.id);
            const Pose2 p = o.trajectory.poseAt(std::stod(t));
            EXPECT_NEAR(std::stod(x), p.x, 1e-9);
            EXPECT_NEAR(std::stod(y), p.y, 1e-9);
            ++rows;
        }
        EXPECT_EQ(rows, trace.size() * sc.movingObstacles.size());
        const std::string svg = readFile(folder + "/run.svg");
        EXPECT_NE(svg.find("class='trace'"), std::string::npos);
        EXPECT_NE(svg.find("class='obstacle'"), std::string::npos);
        return trace;
    }
} // namespace

TEST(ClosedLoop, CrossYieldsToTheOncomingCarAndReachesTheGoal)
{
    const test::TempDir dir;
    const Trajectory trace = runAndJudge("cross", 42, dir);
    // Yielding: the car that cannot be beaten makes the ego slow well below its top speed before the turn.
    const Scenario sc = loadScenario(scenarioFile("cross"));
    double slowest = 1e9;
    for (const TrajectorySample &r : trace)
        if (r.t > 3.0 && r.y < 0.0)
            slowest = std::min(slowest, r.v);
    EXPECT_LT(slowest, 0.5 * sc.vehicle.maxSpeed);
}

TEST(ClosedLoop, WaitStaysOutOfThePassageUntilItIsClear)
{
    const test::TempDir dir;
    const Trajectory trace = runAndJudge("wait", 1, dir);
    const Scenario sc = loadScenario(scenarioFile("wait"));
    const MovingObstacle &car = sc.movingObstacles.front();
    // While the oncoming car is inside the passage (x in [15, 40]), the ego's front stays outside it.
    for (const TrajectorySample &r : trace)
    {
        const double ox = car.trajectory.poseAt(r.t).x;
        if (ox - 0.5 * car.shape.length < 40.0 && ox + 0.5 * car.shape.length > 15.0)
        {
            ASSERT_LT(r.x + 0.5 * sc.vehicle.length, 15.0) << "t = " << r.t;
        }
    }
}

// Back-out: the ego is inside the one-lane passage (x in [15, 40]) when the car that does not stop
// sets off towards it. It backs out: rows with v < 0, up to max_reverse_speed, and while the other
// car is inside the passage the ego has left it (its whole footprint at x < 15, by the 1.5 m bounding
// half-diagonal margin of the heading it has there it is out whatever its heading); then it reaches
// the goal (runAndJudge: judged, at the goal). Control: forward only (max_reverse_speed 0), the same
// seed does not reach the goal.
TEST(ClosedLoop, BackOutReversesOutOfThePassageLetsTheCarPassAndReachesTheGoal)
{
    const test::TempDir dir;
    const Trajectory trace = runAndJudge("back_out", 1, dir);
    const Scenario sc = loadScenario(scenarioFile("back_out"));
    const MovingObstacle &car = sc.movingObstacles.front();
    double slowest = 0.0;
    int passingRows = 0;
    for (const TrajectorySample &r : trace)
    {
        slowest = std::min(slowest, r.v);
        const double ox = car.trajectory.poseAt(r.t).x;
        if (ox + 0.5 * car.shape.length < 20.0 && ox - 0.5 * car.shape.length > 15.0)
        {
            ++passingRows;
            EXPECT_LT(r.x + 0.5 * std::hypot(sc.vehicle.length, sc.vehicle.width), 15.0) << "t = " << r.t;
        }
    }
    EXPECT_LT(slowest, -0.5);
    EXPECT_GE(slowest, -sc.vehicle.maxReverseSpeed * (1.0 + 1e-9));
    EXPECT_GT(passingRows, 10); // the other car passed the mouth of the passage during the run

    Scenario forwardOnly = sc;
    forwardOnly.vehicle.maxReverseSpeed = 0.0;
    const sim::SimulationResult ahead = sim::simulate(forwardOnly, sim::SimulationConfig(), 1);
    EXPECT_FALSE(ahead.reachedGoal);
    for (const TrajectorySample &r : ahead.trace)
        ASSERT_GE(r.v, 0.0) << "t = " << r.t;
}

// Back-out, seed 14: a back-out is taken while the car drives, and another, longer one in the next
// cycles while it still brakes to the first one's pivot. The longer one is built on the path the
// first was built on, so the car backs out once: the trace changes direction twice (into reverse and
// forward again), not four times (a back-out of the back-out's own path drives to its pivot twice and
// reached the goal only at the time limit), and it reaches the goal.
TEST(ClosedLoop, BackOutMadeLongerWhileBrakingToItsPivotBacksOutOnce)
{
    const test::TempDir dir;
    const Trajectory trace = runAndJudge("back_out", 14, dir);
    int changes = 0, way = 0;
    for (const TrajectorySample &r : trace)
    {
        const int now = r.v > 1e-6 ? 1 : r.v < -1e-6 ? -1 : 0;
        if (now != 0 && way != 0 && now != way)
            ++changes;
        way = now != 0 ? now : way;
    }
    EXPECT_EQ(changes, 2);
}

TEST(ClosedLoop, FollowKeepsBehindTheLeaderAndPedestrianEndsAtTheGoal)
{
    const test::TempDir dir;
    const Scenario sc = loadScenario(scenarioFile("follow"));
    const MovingObstacle &leader = sc.movingObstacles.front();
    const Trajectory trace = runAndJudge("follow", 1, dir);
    // No room to pass in the passage: the ego's front stays behind the leader's rear all the way.
    for (const TrajectorySample &r : trace)
        ASSERT_LT(r.x + 0.5 * sc.vehicle.length, leader.trajectory.poseAt(r.t).x - 0.5 * leader.shape.length)
            << "t " << r.t;
    runAndJudge("pedestrian", 2, dir);
}

TEST(ClosedLoop, TraceAccelerationIsTheOneDrivenAndAgreesWithTheSpeed)
{
    // trace.csv's a is the acceleration the car drives with from the row's time on (docs/formats.md),
    // also at the 10 Hz re-timing rows, where a new motion begins. Between rows the motion's
    // acceleration is linear in time except where it jumps (a path node, a re-timing), so dv/dt lies
    // between the two rows' a, up to half a step's change of a on either side when a node falls
    // inside. Rows that end at a re-timing are not judged: the acceleration the old motion ended
    // with is not written (the new one starts with its own).
    const sim::SimulationConfig config;
    const auto atCycle = [&config](double t) { return std::abs(std::remainder(t, config.cycle)) < 1e-6; };
    for (const char *name : {"follow", "wait"})
    {
        const test::TempDir dir;
        const Trajectory trace = runAndJudge(name, 7, dir, config);
        int reTimingRows = 0;
        for (std::size_t k = 1; k + 2 < trace.size(); ++k)
        {
            const TrajectorySample &p = trace[k - 1], &r = trace[k], &q = trace[k + 1], &n = trace[k + 2];
            if (r.v > 0.0 && q.v != r.v)
            {
                EXPECT_NE(r.a, 0.0) << name << ": moving at t = " << r.t << " (v " << r.v << " -> " << q.v << ")";
            }
            if (atCycle(r.t) && r.v > 0.0)
                ++reTimingRows;
            if (atCycle(q.t))
                continue;
            const double dvdt = (q.v - r.v) / (q.t - r.t);
            const double left = atCycle(r.t) ? std::abs(q.a - r.a) : std::abs(r.a - p.a);
            const double slack = 1e-9 + 0.5 * (left + std::abs(n.a - q.a));
            EXPECT_GE(dvdt, std::min(r.a, q.a) - slack) << name << ": t = " << r.t << " a " << r.a << ", " << q.a;
            EXPECT_LE(dvdt, std::max(r.a, q.a) + slack) << name << ": t = " << r.t << " a " << r.a << ", " << q.a;
        }
        EXPECT_GT(reTimingRows, 100) << name; // the check covered many re-timings while moving
    }
}

TEST(ClosedLoop, AScenarioThatCannotBeDoneSafelyEndsStoppedBehindTheBlockerNotCollided)
{
    // Follow with the leader stopping in the middle of the 3.6 m passage for good: the goal cannot be
    // reached. The car must end standing behind it at the time limit, without collision. (Before the
    // tracker predicted stopped tracks to stand, their noisy velocity estimate let the car creep on.)
    Scenario sc = loadScenario(scenarioFile("follow"));
    MovingObstacle &leader = sc.movingObstacles.front();
    leader.trajectory = ScriptedTrajectory({{0.0, {10.0, 0.0, 0.0}}, {13.0, {30.0, 0.0, 0.0}}});
    sc.timeLimit = 40.0;
    for (const std::uint64_t seed : {3u, 7u})
    {
        const sim::SimulationResult res = sim::simulate(sc, sim::SimulationConfig(), seed);
        ASSERT_TRUE(res.planned);
        const test::TempDir dir;
        const std::string folder = dir.file("stuck");
        sim::writeRunFolder(folder, sc, res);
        const Trajectory trace = readTrajectoryCsv(folder + "/trace.csv");
        expectTraceFormat(trace, sc.vehicle);
        EXPECT_EQ(judgeTrace(sc, trace, false), "") << "seed " << seed;
        // Standing still for the last 10 s (not creeping), behind the leader.
        for (const TrajectorySample &r : trace)
            if (r.t >= sc.timeLimit - 10.0)
            {
                ASSERT_EQ(r.v, 0.0) << "seed " << seed << " t " << r.t;
                ASSERT_NEAR(r.x, trace.back().x, 1e-9) << "seed " << seed << " t " << r.t;
            }
        EXPECT_LT(trace.back().x + 0.5 * sc.vehicle.length, 30.0 - 0.5 * leader.shape.length);
        const nlohmann::json m = nlohmann::json::parse(readFile(folder + "/metrics.json"));
        EXPECT_FALSE(m["reached_goal"].get<bool>());
        EXPECT_FALSE(m["collided"].get<bool>());
        EXPECT_TRUE(m["stopped"].get<bool>());
    }
}

TEST(ClosedLoop, BlockedDoesNotPassInFrontOfTheStoppedCarAndGoesWhenItHasLeft)
{
    // The car stands across the lane with its nose towards the free lane, then drives off across it:
    // passing just in front of it is where the ego was hit (20 % missed detections, seed 302). The ego
    // stays behind it while it stands and reaches the goal after it has left.
    const test::TempDir dir;
    const Scenario sc = loadScenario(scenarioFile("blocked"));
    const MovingObstacle &car = sc.movingObstacles.front();
    sim::SimulationConfig missed;
    missed.missProbability = 0.2;
    for (const auto &[seed, config] :
         {std::pair{std::uint64_t{1}, sim::SimulationConfig()}, std::pair{std::uint64_t{302}, missed}})
    {
        const Trajectory trace = runAndJudge("blocked", seed, dir, config);
        const Pose2 stop = car.trajectory.poseAt(10.0); // the scenario's stop: 5.33 to 13.33 s, across the lane
        bool stood = false;
        for (const TrajectorySample &r : trace)
        {
            const Pose2 now = car.trajectory.poseAt(r.t), later = car.trajectory.poseAt(r.t + 0.5);
            if (std::hypot(now.x - stop.x, now.y - stop.y) > 1e-9 ||
                std::hypot(later.x - stop.x, later.y - stop.y) > 1e-9)
                continue; // not standing there (or about to leave)
            stood = true;
            ASSERT_LT(r.x + 0.5 * sc.vehicle.length, stop.x - 0.5 * car.shape.width) << "seed " << seed << " t " << r.t;
        }
        EXPECT_TRUE(stood);
    }
}

TEST(ClosedLoop, BypassKeepsOffTheOncomingCarsLineAndReachesTheGoal)
{
    const test::TempDir dir;
    const Scenario sc = loadScenario(scenarioFile("bypass"));
    const MovingObstacle &car = sc.movingObstacles.front();
    for (const std::uint64_t seed : {200u, 203u})
    {
        const Trajectory trace = runAndJudge("bypass", seed, dir);
        // Where the two cars are level, the ego is off the oncoming car's line: its left side stays
        // right of the other car's right side (the centre-line path overlaps it by 0.1 m).
        bool level = false;
        for (const TrajectorySample &r : trace)
        {
            const Pose2 o = car.trajectory.poseAt(r.t);
            if (std::abs(o.x - r.x) > 0.5 * (car.shape.length + sc.vehicle.length))
                continue;
            level = true;
            ASSERT_LT(r.y + 0.5 * sc.vehicle.width, o.y - 0.5 * car.shape.width) << "seed " << seed << " t " << r.t;
        }
        EXPECT_TRUE(level) << "the cars never passed each other (seed " << seed << ")";
    }
}

TEST(ClosedLoop, BypassEscapesWhereStandingWouldBeSweptByTheOncomingCar)
{
    // Seeds where the ego, with no safe timing, used to stand near the centre line and be hit: standing
    // is not safe there, so the loop must move out of the oncoming car's swept region (judged
    // independently), and does so by escaping at least once in one of them.
    const test::TempDir dir;
    bool escaped = false;
    sim::SimulationConfig noisy;
    noisy.noiseScale = 3.0;
    for (const auto &[seed, config] :
         {std::pair{std::uint64_t{1}, sim::SimulationConfig()}, std::pair{std::uint64_t{21}, sim::SimulationConfig()},
          std::pair{std::uint64_t{200}, noisy}})
    {
        sim::SimulationResult res;
        runAndJudge("bypass", seed, dir, config, &res);
        for (const replanning::CycleReport &c : res.cycles)
            escaped = escaped || c.outcome == replanning::CycleOutcome::Escaping;
    }
    EXPECT_TRUE(escaped) << "none of the seeds needed an escape: the test no longer covers it";
}

TEST(ClosedLoop, RobustnessMissedDetectionsNoiseAndOcclusionDoNotCollide)
{
    // 20 % missed detections, the pedestrian hidden by the parked van and Wait's oncoming car hidden by
    // the walls until late, 3x the noise: each still ends at the goal without collision (judged
    // independently).
    const test::TempDir dir;
    sim::SimulationConfig missed;
    missed.missProbability = 0.2;
    runAndJudge("cross", 7, dir, missed);
    sim::SimulationConfig occluded;
    occluded.occlusion = true;
    runAndJudge("pedestrian", 9, dir, occluded);
    runAndJudge("wait", 9, dir, occluded); // the walls hide the oncoming car: phantom and creep
    sim::SimulationConfig noisy;
    noisy.noiseScale = 3.0;
    runAndJudge("pedestrian", 8, dir, noisy);
}

TEST(ClosedLoop, FirstSolutionPathsStillYieldAndReachTheGoal)
{
    // simulate --first-solution: every planned path is the planner's first (the paper's behaviour); judged
    // independently as every other run. The default (improved, then shortened) drives no longer a way.
    const test::TempDir dir;
    sim::SimulationConfig first;
    first.firstSolution = true;
    sim::SimulationResult with, without;
    runAndJudge("cross", 42, dir, first, &without);
    runAndJudge("bypass", 3, dir, first);
    const Scenario sc = loadScenario(scenarioFile("cross"));
    with = sim::simulate(sc, sim::SimulationConfig(), 42);
    EXPECT_LE(with.pathLength, without.pathLength + 1e-9);
    std::printf("cross seed 42: driven %.2f m by default, %.2f m with --first-solution\n", with.pathLength,
                without.pathLength);
}

TEST(MotionCorridor, KeepsOnlyWhereTheEgoCanMeetTheTrackAndNeverCoversEgoOrGoal)
{
    Scenario sc = loadScenario(scenarioFile("bypass"));
    replanning::CarState car;
    car.pose = sc.start.pose;
    // An exact (no uncertainty) oncoming box at 2.5 m/s on the ego's own line.
    MovingObstacle o = sc.movingObstacles.front();
    o.trajectory = ScriptedTrajectory({{0.0, {40.0, 0.0, M_PI}}, {20.0, {-10.0, 0.0, M_PI}}});
    const timing::ObstacleList moving{std::make_shared<timing::ScriptedObstaclePrediction>(o)};
    replanning::CorridorParams params;
    const std::vector<StaticObstacle> corridor = replanning::motionCorridor(moving, car, sc, params);
    ASSERT_FALSE(corridor.empty());
    const RectangleCorners ego = orientedRectangle(car.pose, sc.vehicle.length, sc.vehicle.width);
    const RectangleCorners goal = orientedRectangle(sc.goal.pose, sc.vehicle.length, sc.vehicle.width);
    const double egoR = 0.5 * std::hypot(sc.vehicle.length, sc.vehicle.width);
    for (const StaticObstacle &s : corridor)
    {
        const auto *poly = std::get_if<PolygonObstacle>(&s);
        ASSERT_NE(poly, nullptr);
        EXPECT_FALSE(rectangleIntersectsPolygon(ego, poly->vertices));
        EXPECT_FALSE(rectangleIntersectsPolygon(goal, poly->vertices));
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto &v : poly->vertices)
            c += v / static_cast<double>(poly->vertices.size());
        // The piece's time on the script (x = 40 - 2.5 t) lies in the ego's arrival window there.
        const double tau = (40.0 - c.x()) / 2.5;
        const double side =
            std::max((poly->vertices[0] - poly->vertices[1]).norm(), (poly->vertices[1] - poly->vertices[2]).norm());
        const double grow = 0.5 * (side - o.shape.length);
        EXPECT_GT(grow, 0.4); // at least the two shapes' covering-circle overhangs (0.26 + 0.22 m)
        const double halfDiag = 0.5 * std::hypot(o.shape.length, o.shape.width) + grow;
        const double gap = std::max(0.0, c.norm() - egoR - halfDiag);
        EXPECT_GE(tau + 1e-6,
                  replanning::earliestArrival(gap, 0.0, sc.vehicle.maxAccel, sc.vehicle.maxSpeed) - params.slack);
        EXPECT_LE(tau - 1e-6, gap / params.slowSpeed + params.slack);
    }
    // Closed form of the arrival time: 1 m/s^2 from rest to 3 m/s (4.5 m in 3 s), then cruising.
    EXPECT_NEAR(replanning::earliestArrival(2.0, 0.0, 1.0, 3.0), 2.0, 1e-12);
    EXPECT_NEAR(replanning::earliestArrival(10.5, 0.0, 1.0, 3.0), 5.0, 1e-12);
    EXPECT_NEAR(replanning::earliestArrival(6.0, 3.0, 1.0, 3.0), 2.0, 1e-12);
}

TEST(OcclusionPhantom, StartsAtTheFirstHiddenPathPointAndDrivesBackClearOfWalls)
{
    Scenario sc;
    sc.bounds = {-5.0, -10.0, 60.0, 10.0};
    const std::vector<CurveSegment> path{{PathNode{{0.0, 0.0, 0.0}, 0.0, 0.0}, CubicCurvatureCurve(0, 0, 0, 0, 40.0)}};
    const Eigen::Vector2d sensor(0.0, -3.0);
    replanning::PhantomParams params;
    EXPECT_FALSE(replanning::occlusionPhantom(path, 0.0, 5.0, sensor, sc, params)) << "nothing hides the path";

    // A wall beside the path: x in [10, 14], y in [-2.5, -1].
    PolygonObstacle wall;
    wall.vertices = {{10.0, -2.5}, {14.0, -2.5}, {14.0, -1.0}, {10.0, -1.0}};
    sc.staticObstacles.push_back(wall);
    const auto phantom = replanning::occlusionPhantom(path, 0.0, 5.0, sensor, sc, params);
    ASSERT_TRUE(phantom.has_value());
    // Brute force: the first sampled path point whose sight line crosses a wall edge.
    double firstHidden = -1.0;
    for (double x = params.step; x <= 40.0 && firstHidden < 0.0; x += params.step)
        for (std::size_t i = 0; i < 4; ++i)
            if (segmentsIntersect(sensor, {x, 0.0}, wall.vertices[i], wall.vertices[(i + 1) % 4]))
                firstHidden = x;
    ASSERT_GT(firstHidden, 0.0);
    const std::vector<Waypoint> &w = phantom->trajectory.waypoints();
    ASSERT_GE(w.size(), 2u);
    EXPECT_NEAR(w.front().pose.x, firstHidden, 1e-9);
    EXPECT_NEAR(w.front().t, 5.0, 1e-12);
    EXPECT_NEAR(w.back().pose.x, 0.0, 1e-9); // ends at the ego's place...
    EXPECT_GE(w.back().pose.y, 0.0);         // ...on its right, i.e. the ego's left
    for (std::size_t i = 1; i < w.size(); ++i)
    {
        const double d = std::hypot(w[i].pose.x - w[i - 1].pose.x, w[i].pose.y - w[i - 1].pose.y);
        EXPECT_NEAR(d / (w[i].t - w[i - 1].t), params.speed, 1e-6 + 1e-3 / (w[i].t - w[i - 1].t));
        EXPECT_LT(w[i].pose.x, w[i - 1].pose.x); // towards the ego
        EXPECT_NEAR(std::abs(angleDifference(w[i].pose.theta, M_PI)), 0.0, 1e-9);
    }
    for (const Waypoint &p : w)
    {
        EXPECT_LE(p.pose.y, params.maxShift + 1e-9);
        EXPECT_FALSE(rectangleHitsStaticObstacle(orientedRectangle(p.pose, params.length, params.width), sc));
    }
}
