// The replanning loop's cycle as a state machine, with injected planners on a straight road built
// here: which outcome each cycle reports, when replans are launched and what is adopted, judged
// against the timeline the config implies (warm-up, replan timer, planning budgets in whole cycles).
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/replanning/ReplanningLoop.h"

using namespace lastmile;
using namespace lastmile::replanning;

namespace
{
    constexpr double GOAL_X = 50.0;

    /** A straight 60 m road along y = 0, start at rest at x = 0, goal at x = 50. */
    Scenario road()
    {
        Scenario map;
        map.bounds = {-5.0, -6.0, 60.0, 6.0};
        map.start.pose = {0.0, 0.0, 0.0};
        map.goal.pose = {GOAL_X, 0.0, 0.0};
        return map;
    }

    /** The known path: straight from \e start (on the road's line, heading along it) to the goal, in 5 m pieces. */
    std::vector<CurveSegment> straightPath(const Pose2 &start)
    {
        std::vector<CurveSegment> segments;
        for (double x = start.x, s = 0.0; x < GOAL_X - 1e-9;)
        {
            const double length = std::min(5.0, GOAL_X - x);
            segments.push_back({PathNode{{x, 0.0, 0.0}, 0.0, s}, CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, length)});
            x += length;
            s += length;
        }
        return segments;
    }

    /** 10 m straight back from \e start (driven in reverse, heading kept), in 5 m pieces. */
    std::vector<CurveSegment> straightBack(const Pose2 &start)
    {
        std::vector<CurveSegment> segments;
        for (int k = 0; k < 2; ++k)
            segments.push_back({PathNode{{start.x - 5.0 * k, start.y, start.theta}, 0.0, 5.0 * k, true},
                                CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 5.0)});
        return segments;
    }

    /** A planner that answers the first request with the known path and every later one with \e later. */
    class FakePlanner
    {
    public:
        enum class Later
        {
            KnownPath,
            Timeout,
            StraightBack ///< straightBack() from the request's start
        };

        explicit FakePlanner(Later later) : later_(later) {}

        PlannedPath operator()(const PathRequest &request)
        {
            std::lock_guard<std::mutex> lock(mutex_);
            ++calls_;
            if (calls_ > 1 && later_ == Later::Timeout)
                return {ScenarioPlanStatus::Timeout, {}};
            if (calls_ > 1 && later_ == Later::StraightBack)
                return {ScenarioPlanStatus::Solved, straightBack(request.problem.start.pose)};
            return {ScenarioPlanStatus::Solved, straightPath(request.problem.start.pose)};
        }

        int calls() const
        {
            std::lock_guard<std::mutex> lock(mutex_);
            return calls_;
        }

    private:
        const Later later_;
        mutable std::mutex mutex_;
        int calls_{0};
    };

    /** The loop's planner, calling \e fake (shared with the test, which reads its calls). */
    PathPlanner plannerOf(const std::shared_ptr<FakePlanner> &fake)
    {
        return [fake](const PathRequest &request) { return (*fake)(request); };
    }

    /** One exact detection of a disk of radius \e r at (x, y). */
    timing::Detection diskAt(double x, double y, double r)
    {
        timing::Detection d;
        d.position = Eigen::Vector2d(x, y);
        d.shape = ObstacleShape::disk(r);
        return d;
    }

    /** One scan of a disk of radius 0.5 standing at (x, 0), exact. */
    timing::DetectionScan standingDiskAt(double t, double x)
    {
        timing::DetectionScan scan;
        scan.t = t;
        scan.detections.push_back(diskAt(x, 0.0, 0.5));
        return scan;
    }

    /** Scans with nothing before t = 4 s, then a standing disk 15 m ahead of where \e loop's car is at
        that time (its x in \e blockerX) in every scan. */
    auto blockerAhead(const ReplanningLoop &loop, double &blockerX)
    {
        return [&loop, &blockerX](double t) -> std::vector<timing::DetectionScan>
        {
            if (t + 1e-9 < 4.0)
                return {};
            if (blockerX < 0.0)
                blockerX = loop.trajectory().stateAt(t).pose.x + 15.0;
            return {standingDiskAt(t, blockerX)};
        };
    }

    ReplanningConfig exactSensorConfig()
    {
        ReplanningConfig config;
        config.tracker.measurementStd = 1e-3;
        return config;
    }

    /** Cycles at 10 Hz from t = 0 to \e until; the robot executes the trajectory exactly. \e scans(t)
        gives the cycle's scans; \e speeds (if given) gets the robot's speed at each cycle. */
    template <class Scans>
    std::vector<CycleReport> drive(ReplanningLoop &loop, double until, Scans scans,
                                   std::vector<double> *speeds = nullptr)
    {
        std::vector<CycleReport> reports;
        const double cycle = loop.config().cycle;
        for (int k = 0; k * cycle <= until + 1e-9; ++k)
        {
            const double t = k * cycle;
            const CarState at = loop.trajectory().stateAt(t);
            if (speeds)
                speeds->push_back(at.v);
            reports.push_back(loop.cycle({t, at.pose, at.kappa, at.v, at.a}, scans(t)));
            EXPECT_FALSE(reports.back().reason.empty()) << "t " << t;
        }
        return reports;
    }

    std::vector<timing::DetectionScan> nothing(double)
    {
        return {};
    }

    /** The report of the first cycle at or after \e t. */
    const CycleReport &at(const std::vector<CycleReport> &reports, double t)
    {
        for (const CycleReport &r : reports)
            if (r.t >= t - 1e-9)
                return r;
        return reports.back();
    }

    /** The times of the cycles that launched a replan. */
    std::vector<double> launchTimes(const std::vector<CycleReport> &reports)
    {
        std::vector<double> times;
        for (const CycleReport &r : reports)
            if (r.replanAttempted)
                times.push_back(r.t);
        return times;
    }

    /** Cycles from a replan's launch until it is collected: its budget rounded up to whole cycles. */
    double collectionDelay(double budget, double cycle)
    {
        return std::ceil(budget / cycle - 1e-9) * cycle;
    }
} // namespace

TEST(ReplanningStates, TheFirstPlansFailureIsThePlannersStatus)
{
    const struct
    {
        PlannedPath answer;
        const char *failure;
    } cases[] = {{{ScenarioPlanStatus::InvalidStart, {}}, "invalid_start"},
                 {{ScenarioPlanStatus::InvalidGoal, {}}, "invalid_goal"},
                 {{ScenarioPlanStatus::Timeout, {}}, "timeout"},
                 {{ScenarioPlanStatus::NoPath, {}}, "no_path"},
                 {{ScenarioPlanStatus::Solved, {}}, "no_path"}}; // "solved" without a path is none
    for (const auto &c : cases)
    {
        ReplanningLoop loop(road(), ReplanningConfig(), 1, [&c](const PathRequest &) { return c.answer; });
        EXPECT_FALSE(loop.initialize()) << c.failure;
        EXPECT_EQ(loop.initialFailure(), c.failure);
    }
    // Control: the known path is a first path.
    ReplanningLoop loop(road(), ReplanningConfig(), 1,
                        plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
    EXPECT_TRUE(loop.initialize());
    EXPECT_EQ(loop.initialFailure(), "");
}

TEST(ReplanningStates, AtRestItWarmsUpThenDrivesTheKnownPathWithoutReplanning)
{
    const auto fake = std::make_shared<FakePlanner>(FakePlanner::Later::Timeout);
    const ReplanningConfig config = exactSensorConfig();
    ReplanningLoop loop(road(), config, 1, plannerOf(fake));
    ASSERT_TRUE(loop.initialize());
    std::vector<double> speeds;
    const std::vector<CycleReport> reports = drive(loop, 40.0, nothing, &speeds);
    for (const CycleReport &r : reports)
    {
        EXPECT_EQ(r.outcome, r.t + 1e-9 < config.startupDelay ? CycleOutcome::Warmup : CycleOutcome::Timed)
            << "t " << r.t;
        EXPECT_FALSE(r.replanAttempted) << "t " << r.t;
    }
    EXPECT_EQ(fake->calls(), 1); // the first path only: nothing failed
    EXPECT_EQ(loop.replans(), 0);
    // It drove the known path to the goal and stands there.
    const CarState end = loop.trajectory().stateAt(loop.trajectory().endTime());
    EXPECT_NEAR(end.pose.x, GOAL_X, 1e-6);
    EXPECT_NEAR(end.pose.y, 0.0, 1e-9);
    EXPECT_EQ(end.v, 0.0);
    // Driven (50 m at up to max_speed take well under 30 s), then standing at the goal.
    EXPECT_GT(*std::max_element(speeds.begin(), speeds.end()), 0.0);
    for (std::size_t k = 300; k < speeds.size(); ++k)
        EXPECT_EQ(speeds[k], 0.0) << "t " << reports[k].t;
}

TEST(ReplanningStates, WithAFailingPlannerABlockerMakesItBrakeAndRetryOnTheReplanTimer)
{
    // Driving along the road, a standing obstacle appears on the path 15 m ahead: no timing passes it.
    // The first failing cycle brakes (the last trajectory runs into it); then the stopping motion is
    // kept. The replan timer launches a replan replanTimer after timing first failed, and after each
    // failed one (the planner always fails) replanTimer after it was collected.
    const auto fake = std::make_shared<FakePlanner>(FakePlanner::Later::Timeout);
    const ReplanningConfig config = exactSensorConfig();
    auto loop = std::make_unique<ReplanningLoop>(road(), config, 1, plannerOf(fake));
    ASSERT_TRUE(loop->initialize());
    double blockerX = -1.0;
    const auto scans = blockerAhead(*loop, blockerX);
    std::vector<double> speeds;
    const std::vector<CycleReport> reports = drive(*loop, 20.0, scans, &speeds);
    const CarState end = loop->trajectory().stateAt(20.0);
    EXPECT_EQ(loop->replans(), 0);
    loop.reset(); // waits for a replan still running

    double firstFailure = -1.0;
    for (const CycleReport &r : reports)
        if (r.outcome != CycleOutcome::Timed && r.outcome != CycleOutcome::Warmup)
        {
            firstFailure = r.t;
            break;
        }
    ASSERT_GT(firstFailure, 4.0) << "the blocker never stopped the timing";
    EXPECT_EQ(at(reports, firstFailure).outcome, CycleOutcome::Braking);
    for (const CycleReport &r : reports)
        if (r.t > firstFailure + 1e-9)
        {
            EXPECT_EQ(r.outcome, CycleOutcome::Kept) << "t " << r.t; // the stop before the blocker is clear
        }

    const std::vector<double> launches = launchTimes(reports);
    ASSERT_GE(launches.size(), 3u);
    EXPECT_NEAR(launches.front(), firstFailure + config.replanTimer, 1e-9);
    for (std::size_t k = 1; k < launches.size(); ++k)
    {
        // Launched moving, the budget is replanPlanTime; standing, standingPlanTime.
        const double speed = speeds[static_cast<std::size_t>(std::lround(launches[k - 1] / config.cycle))];
        const double budget = speed > 0.0 ? config.replanPlanTime : config.standingPlanTime;
        EXPECT_NEAR(launches[k] - launches[k - 1], collectionDelay(budget, config.cycle) + config.replanTimer, 1e-9)
            << "attempt " << k << " (speed " << speed << " at the one before)";
    }
    EXPECT_EQ(fake->calls(), 1 + static_cast<int>(launches.size())); // the first path, then one per launch
    // Stopped before the blocker, clear of it.
    EXPECT_EQ(end.v, 0.0);
    EXPECT_LT(end.pose.x + 0.5 * road().vehicle.length, blockerX - 0.5);
}

TEST(ReplanningStates, AJoiningReplanWithoutAFullTimingIsAdoptedForItsFirstPart)
{
    // A standing obstacle far ahead on the path from the start: no timing reaches the goal, standing
    // at the start is clear (Kept). The timer's replan, launched standing, returns the known path
    // from where the car stands; neither path can be timed to the goal, but its first
    // partialReplanDistance with the stop there is clear: adopted (Replanned), a motion that ends
    // standing exactly that far along the new path.
    const auto fake = std::make_shared<FakePlanner>(FakePlanner::Later::KnownPath);
    const ReplanningConfig config = exactSensorConfig();
    ReplanningLoop loop(road(), config, 1, plannerOf(fake));
    ASSERT_TRUE(loop.initialize());
    const std::vector<CycleReport> reports =
        drive(loop, 4.0, [](double t) { return std::vector<timing::DetectionScan>{standingDiskAt(t, 40.0)}; });

    const double firstFailure = config.startupDelay; // the first cycle after the warm-up
    EXPECT_EQ(at(reports, firstFailure).outcome, CycleOutcome::Kept);
    const double launch = firstFailure + config.replanTimer;
    const double adopted = launch + collectionDelay(config.standingPlanTime, config.cycle);
    ASSERT_EQ(launchTimes(reports).front(), at(reports, launch).t);
    EXPECT_NEAR(launchTimes(reports).front(), launch, 1e-9);
    for (const CycleReport &r : reports)
    {
        if (r.t < firstFailure - 1e-9)
        {
            EXPECT_EQ(r.outcome, CycleOutcome::Warmup) << "t " << r.t;
        }
        else if (r.t < adopted - 1e-9)
        {
            EXPECT_EQ(r.outcome, CycleOutcome::Kept) << "t " << r.t;
        }
        else if (r.outcome == CycleOutcome::Replanned)
        {
            EXPECT_NEAR(r.t, adopted, 1e-9); // once
        }
    }
    EXPECT_EQ(at(reports, adopted).outcome, CycleOutcome::Replanned);
    EXPECT_FALSE(at(reports, adopted).escape);
    EXPECT_EQ(loop.replans(), 1);
    EXPECT_EQ(fake->calls(), 2);
    // The adopted path is the planner's, and its motion stops partialReplanDistance along it.
    ASSERT_EQ(loop.paths().back().size(), straightPath(road().start.pose).size());
    const CarState stop = loop.trajectory().stateAt(1e6);
    EXPECT_EQ(stop.v, 0.0);
    EXPECT_NEAR(stop.pathS, config.partialReplanDistance, 1e-6);
    EXPECT_NEAR(stop.pose.x, config.partialReplanDistance, 1e-6);
}

TEST(ReplanningStates, AMovingTracksPredictionGrowsByItsManoeuvreEnvelopeAStandingOnesDoesNot)
{
    // A car driving along y = 4 at 3 m/s beside the road and a pedestrian standing at (30, -4): the
    // loop's predictions with and without the envelopes differ by maneuverRadius() of the car's
    // speed on the car alone (a standing track is predicted to stand: it gets none).
    const auto scans = [](double t)
    {
        timing::DetectionScan scan;
        scan.t = t;
        timing::Detection car;
        car.position = Eigen::Vector2d(10.0 + 3.0 * t, 4.0);
        car.shape = ObstacleShape::box(4.5, 1.9);
        car.heading = 0.0;
        timing::Detection walker;
        walker.position = Eigen::Vector2d(30.0, -4.0);
        walker.shape = ObstacleShape::disk(0.3);
        scan.detections = {car, walker};
        return std::vector<timing::DetectionScan>{scan};
    };
    ReplanningConfig plain = exactSensorConfig();
    plain.carManeuvers.horizon = plain.pedestrianManeuvers.horizon = 0.0;
    ReplanningConfig envelope = plain;
    envelope.carManeuvers.horizon = envelope.pedestrianManeuvers.horizon = 2.0;
    const auto fake = std::make_shared<FakePlanner>(FakePlanner::Later::KnownPath);
    ReplanningLoop a(road(), plain, 1, plannerOf(fake)), b(road(), envelope, 1, plannerOf(fake));
    ASSERT_TRUE(a.initialize());
    ASSERT_TRUE(b.initialize());
    drive(a, 2.0, scans);
    drive(b, 2.0, scans);
    ASSERT_EQ(a.predictions().size(), 2u);
    ASSERT_EQ(b.predictions().size(), 2u);
    const double t = a.tracker().lastScanTime();
    for (std::size_t k = 0; k < 2; ++k)
    {
        const bool isCar = a.predictions()[k]->shape().type == ObstacleShape::Type::Box;
        for (double tau : {0.5, 1.5, 3.0})
        {
            const double grown =
                b.predictions()[k]->uncertaintyRadius(t + tau) - a.predictions()[k]->uncertaintyRadius(t + tau);
            if (isCar)
                EXPECT_NEAR(grown, timing::maneuverRadius(3.0, tau, envelope.carManeuvers), 0.05 * tau) << tau;
            else
                EXPECT_EQ(grown, 0.0) << "a standing pedestrian, tau " << tau;
        }
    }
}

namespace
{
    /** One exact scan of a disk of radius 0.5 driving along the road's line towards x = 0 at 2 m/s from x = 30. */
    std::vector<timing::DetectionScan> oncomingDisk(double t)
    {
        timing::DetectionScan scan = standingDiskAt(t, 30.0 - 2.0 * t);
        return {scan};
    }

    /** The loop's escape replans while it stands at the start in the oncoming disk's way, the planner
        always failing: the reports of 10 s. */
    std::vector<CycleReport> standInTheWay(const ReplanningConfig &config)
    {
        ReplanningLoop loop(road(), config, 1, plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
        EXPECT_TRUE(loop.initialize());
        std::vector<double> speeds;
        std::vector<CycleReport> reports = drive(loop, 10.0, oncomingDisk, &speeds);
        for (std::size_t k = 0; k < speeds.size(); ++k)
            EXPECT_EQ(speeds[k], 0.0) << "t " << reports[k].t; // it never drives off: the disk is coming
        return reports;
    }
} // namespace

TEST(ReplanningStates, StandingInAMoversWayItsEscapeReplansTakeAtMostTheStandingShareOfACore)
{
    // The car stands at the start; a disk comes along the road at it, so standing is not clear and
    // every replan is an escape (escapePlanTime). Back to back (share 1) a replan starts as soon as the
    // last is collected; with a share of 0.2 the next starts escapePlanTime / 0.2 after the last, once
    // the car has stood standingGrace, and until the disk is predicted to reach the car within
    // standingUrgentTime (not within these 10 s at 1 s; from the start at 60 s: back to back again).
    const struct
    {
        double share, urgent, grace, spacing;
    } cases[] = {{1.0, 1.0, 0.0, 0.5}, {0.2, 1.0, 0.0, 2.5}, {0.2, 60.0, 0.0, 0.5}, {0.2, 1.0, 4.0, 2.5}};
    for (const auto &k : cases)
    {
        ReplanningConfig config = exactSensorConfig();
        config.standingReplanShare = k.share;
        config.standingUrgentTime = k.urgent;
        config.standingUrgentReplans = 1000; // every urgent escape; the cap per wait: the next test
        config.standingGrace = k.grace;
        const std::vector<CycleReport> reports = standInTheWay(config);
        const std::vector<double> launches = launchTimes(reports);
        ASSERT_GE(launches.size(), 3u) << "share " << k.share;
        for (const CycleReport &r : reports)
            EXPECT_EQ(r.replanBudget, r.replanAttempted ? config.escapePlanTime : 0.0) << "t " << r.t;
        const double backToBack = collectionDelay(config.escapePlanTime, config.cycle);
        ASSERT_EQ(k.spacing, std::max(backToBack, k.urgent < 10.0 ? config.escapePlanTime / k.share : 0.0));
        // Within the grace (the car stands from t = 0) back to back; after it, the share's spacing.
        double graceEnd = launches.front();
        for (std::size_t j = 1; j < launches.size(); ++j)
        {
            const bool inGrace = launches[j - 1] + backToBack < k.grace - 1e-9;
            EXPECT_NEAR(launches[j] - launches[j - 1], inGrace ? backToBack : k.spacing, 1e-9)
                << "share " << k.share << ", urgent " << k.urgent << ", grace " << k.grace << ", attempt " << j;
            if (inGrace)
                graceEnd = launches[j];
        }
        EXPECT_EQ(graceEnd > launches.front(), k.grace > 0.0) << "grace " << k.grace;
        // The planning budget over the time from the last launch in the grace: its share of a core (one
        // launch's worth of rounding at the end).
        double budget = 0.0;
        for (const CycleReport &r : reports)
            if (r.t >= graceEnd - 1e-9)
                budget += r.replanBudget;
        const double span = reports.back().t - graceEnd + config.cycle;
        const double share = config.escapePlanTime / k.spacing;
        EXPECT_LE(budget, share * span + config.escapePlanTime) << "share " << k.share;
        EXPECT_GE(budget, share * span - config.escapePlanTime) << "share " << k.share;
    }
}

TEST(ReplanningStates, AWaitLetsAtMostStandingUrgentReplansEscapesPastTheShare)
{
    // As above, the disk predicted to reach the car within standingUrgentTime from the start (60 s),
    // no grace: after the first launch, standingUrgentReplans escapes run back to back, then the
    // share's spacing holds for the rest of the wait.
    for (const int cap : {0, 3})
    {
        ReplanningConfig config = exactSensorConfig();
        config.standingReplanShare = 0.2;
        config.standingUrgentTime = 60.0;
        config.standingUrgentReplans = cap;
        config.standingGrace = 0.0;
        const std::vector<double> launches = launchTimes(standInTheWay(config));
        ASSERT_GE(launches.size(), static_cast<std::size_t>(cap) + 3u) << "cap " << cap;
        const double backToBack = collectionDelay(config.escapePlanTime, config.cycle);
        const double spaced = config.escapePlanTime / config.standingReplanShare;
        for (std::size_t j = 1; j < launches.size(); ++j)
            EXPECT_NEAR(launches[j] - launches[j - 1], j <= static_cast<std::size_t>(cap) ? backToBack : spaced, 1e-9)
                << "cap " << cap << ", attempt " << j;
    }
}

TEST(ReplanningStates, CreepsShorterThanTheReleaseDistanceContinueTheWait)
{
    // As above (share 0.2, grace 2 s), but the car reports a creep of 1 cm every 1.5 s: one cycle at
    // 0.1 m/s, then it stands again, 6 cm from its start by the end. Creeps shorter than
    // standingReleaseDistance continue the wait: from the end of the grace, replans are spaced
    // escapePlanTime / share, creeps or not. With a release distance of 0 every creep begins a new wait
    // with its own grace, so no wait lasts 2 s and the replans run back to back throughout.
    for (const double release : {0.5, 0.0})
    {
        ReplanningConfig config = exactSensorConfig();
        config.standingReplanShare = 0.2;
        config.standingGrace = 2.0;
        config.standingUrgentTime = 0.0; // the share alone, as the disk nears
        config.standingReleaseDistance = release;
        ReplanningLoop loop(road(), config, 1, plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
        ASSERT_TRUE(loop.initialize());
        std::vector<CycleReport> reports;
        int creeps = 0;
        for (int k = 0; k * config.cycle <= 10.0 + 1e-9; ++k)
        {
            const double t = k * config.cycle;
            const CarState at = loop.trajectory().stateAt(t);
            // The disk is coming: the loop never drives off (after a creep it brakes from the creep's speed).
            ASSERT_LE(std::abs(at.v), 0.1) << "t " << t;
            const bool creeping = k % 15 == 14;
            creeps += creeping ? 1 : 0;
            Pose2 pose = at.pose;
            pose.x += 0.01 * creeps;
            reports.push_back(loop.cycle({t, pose, at.kappa, creeping ? 0.1 : 0.0, 0.0}, oncomingDisk(t)));
        }
        const std::vector<double> launches = launchTimes(reports);
        ASSERT_GE(launches.size(), 4u) << "release " << release;
        const double backToBack = collectionDelay(config.escapePlanTime, config.cycle);
        const double spaced = config.escapePlanTime / config.standingReplanShare;
        double widest = 0.0;
        for (std::size_t j = 1; j < launches.size(); ++j)
        {
            const double gap = launches[j] - launches[j - 1];
            widest = std::max(widest, gap);
            if (release > 0.0 && launches[j - 1] + backToBack >= config.standingGrace - 1e-9)
            {
                EXPECT_NEAR(gap, spaced, 1e-9) << "attempt " << j << " at t " << launches[j];
            }
        }
        if (release > 0.0)
        {
            EXPECT_NEAR(widest, spaced, 1e-9);
        }
        else
        {
            EXPECT_LT(widest, spaced - 1e-9) << "no creep should leave a wait of the grace";
        }
    }
}

TEST(ReplanningStates, AReplanThatStartsBackwardsIsTakenStandingButNotWhileDrivingForward)
{
    // Reversing allowed. Driving along the road, a standing obstacle appears 15 m ahead: the car brakes.
    // Every replan answers 10 m straight back from its start. The timer's first replan is launched while
    // the car still drives forward (it brakes from max_speed for 3 s, the timer runs 2 s), from where the
    // car will be at the next cycle: a path that starts backwards cannot be driven from a car moving
    // forward, so it is not taken. A later one, launched standing, is taken: the car then reverses.
    const auto fake = std::make_shared<FakePlanner>(FakePlanner::Later::StraightBack);
    const ReplanningConfig config = exactSensorConfig();
    Scenario map = road();
    map.vehicle.maxReverseSpeed = 1.5;
    auto loop = std::make_unique<ReplanningLoop>(map, config, 1, plannerOf(fake));
    ASSERT_TRUE(loop->initialize());
    double blockerX = -1.0;
    const auto scans = blockerAhead(*loop, blockerX);
    std::vector<double> speeds;
    const std::vector<CycleReport> reports = drive(*loop, 20.0, scans, &speeds);
    const int replans = loop->replans();
    loop.reset();

    const std::vector<double> launches = launchTimes(reports);
    ASSERT_GE(launches.size(), 2u);
    const auto speedAt = [&](double t) { return speeds[static_cast<std::size_t>(std::lround(t / config.cycle))]; };
    ASSERT_GT(speedAt(launches[0]), 0.0) << "the first replan is to be launched while driving";
    // Collected while the car still drives (or stands after braking): not taken either way.
    const double firstCollected = launches[0] + collectionDelay(config.replanPlanTime, config.cycle);
    EXPECT_NE(at(reports, firstCollected).outcome, CycleOutcome::Replanned);
    EXPECT_TRUE(at(reports, firstCollected).replanCollected);
    // Taken once, from a launch while standing; after it the car drives backwards.
    EXPECT_EQ(replans, 1);
    double adopted = -1.0;
    for (const CycleReport &r : reports)
        if (r.outcome == CycleOutcome::Replanned)
            adopted = r.t;
    ASSERT_GT(adopted, firstCollected);
    double launchedAt = -1.0;
    for (const double l : launches)
        if (l < adopted - 1e-9)
            launchedAt = l;
    EXPECT_EQ(speedAt(launchedAt), 0.0) << "the adopted replan was launched at t " << launchedAt;
    EXPECT_LT(*std::min_element(speeds.begin(), speeds.end()), 0.0);
    for (std::size_t k = 0; k < speeds.size(); ++k)
    {
        if (reports[k].t < adopted - 1e-9)
        {
            EXPECT_GE(speeds[k], 0.0) << "t " << reports[k].t; // no reversing before it
        }
    }
}

namespace
{
    /** Scans of a pedestrian (disk of radius 0.35) standing at (x, -offset), with the default sensing
        noise from a fixed seed: the same noise whatever the offset, so the tracker's estimates differ
        by the offset alone. */
    struct StandingPedestrian
    {
        double offset;
        double x{25.0};
        std::mt19937 rng{11};
        std::normal_distribution<double> noise{0.0, 0.1};

        std::vector<timing::DetectionScan> operator()(double t)
        {
            timing::Detection d;
            d.position = Eigen::Vector2d(x + noise(rng), -offset + noise(rng));
            d.shape = ObstacleShape::disk(0.35);
            timing::DetectionScan scan;
            scan.t = t;
            scan.detections.push_back(d);
            return {scan};
        }
    };
} // namespace

TEST(ReplanningStates, APedestrianStandingAtTheKerbDoesNotStopTheCarBesideIt)
{
    // A pedestrian (disk of radius 0.35) stands 2.75 m beside the road's line at x = 25, seen with the
    // default sensing noise (0.1 m, seeded). The tracker predicts it to stand, its radius grown by the
    // velocity estimate's noise. Capped at standingUncertaintyCapTime (0.3 s) the radius leaves the car
    // its lane and it drives past to the goal; capped at 1 s, as a moving track's, the grown disk
    // reaches into the car's three-circle footprint, no timing passes it and the car stops before it.
    for (const double cap : {ReplanningConfig().standingUncertaintyCapTime, 1.0})
    {
        ReplanningConfig config;
        config.standingUncertaintyCapTime = cap;
        ReplanningLoop loop(road(), config, 1, plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
        ASSERT_TRUE(loop.initialize());
        drive(loop, 40.0, StandingPedestrian{2.75});
        const CarState end = loop.trajectory().stateAt(40.0);
        if (cap < 1.0)
        {
            EXPECT_NEAR(end.pose.x, GOAL_X, 1e-6);
            EXPECT_EQ(end.v, 0.0);
        }
        else
        {
            EXPECT_LT(end.pose.x, 25.0) << "the control passed: the grown disk no longer reaches the lane";
        }
    }
}

TEST(ReplanningStates, ACarThatAStandingTracksGrownRadiusCoversLeavesButComesNoCloser)
{
    // The car stands at the start; a pedestrian (the kerb one's disk and noise) stands 0.4 m from the
    // car's circles, within the radius its standing prediction grows to (about 0.5 m): every timing
    // would start inside it. Beside the car's middle circle, the straight path keeps the car's
    // circles 0.4 m off: the car drives off to the goal. Straight ahead of the front circle, the
    // path would drive into the pedestrian: the car stays. Judged on the pedestrian's true disk.
    const Scenario map = road();
    const CircleFootprint footprint(map.vehicle.length, map.vehicle.width);
    const std::vector<Circle> start = footprint.circlesAt(map.start.pose);
    constexpr double GAP = 0.4, RADIUS = 0.35;
    const Circle &middle = start[start.size() / 2], &front = start.back();
    for (const bool beside : {true, false})
    {
        const Eigen::Vector2d at = beside ? Eigen::Vector2d(middle.centre.x(), -(middle.radius + RADIUS + GAP))
                                          : Eigen::Vector2d(front.centre.x() + front.radius + RADIUS + GAP, 0.0);
        ReplanningLoop loop(map, ReplanningConfig(), 1,
                            plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
        ASSERT_TRUE(loop.initialize());
        drive(loop, 40.0, StandingPedestrian{-at.y(), at.x()});
        double clearance = HUGE_VAL;
        for (double t = 0.0; t <= 40.0; t += 0.05)
            for (const Circle &c : footprint.circlesAt(loop.trajectory().stateAt(t).pose))
                clearance = std::min(clearance, (c.centre - at).norm() - c.radius - RADIUS);
        const CarState end = loop.trajectory().stateAt(40.0);
        if (beside)
        {
            EXPECT_NEAR(end.pose.x, GOAL_X, 1e-6) << "the car stays beside the pedestrian";
            EXPECT_EQ(end.v, 0.0);
            EXPECT_GT(clearance, GAP - 0.05);
        }
        else
        {
            EXPECT_LT(end.pose.x, map.start.pose.x + 0.05) << "the car drove towards the pedestrian";
            EXPECT_GT(clearance, GAP - 0.05);
        }
    }
}

TEST(ReplanningStates, PastAPedestrianBesideTheWayTheCarKeepsThePassingSpeed)
{
    // The same pedestrian at the kerb, 2.75 m beside the road's line: its body is 1.45 m from the car's
    // side as the car passes. With pedestrianPassingSpeed 1.5 m/s the car's speed is at most that
    // wherever its exact body is within pedestrianPassingDistance (2 m) of the pedestrian's true disk;
    // by default (no limit, the control) it passes at more than 2.5 m/s. Both reach the goal.
    const Scenario map = road();
    const CircleFootprint body(map.vehicle.length, map.vehicle.width);
    const Eigen::Vector2d pedestrian(25.0, -2.75);
    for (const double limit : {1.5, HUGE_VAL})
    {
        ReplanningConfig config;
        config.pedestrianPassingSpeed = limit;
        ReplanningLoop loop(map, config, 1, plannerOf(std::make_shared<FakePlanner>(FakePlanner::Later::Timeout)));
        ASSERT_TRUE(loop.initialize());
        StandingPedestrian scans{2.75};
        double fastestBeside = 0.0; // at the cycles, each driven exactly from the loop's trajectory then
        for (int k = 0; k <= 400; ++k)
        {
            const double t = k * config.cycle;
            const CarState at = loop.trajectory().stateAt(t);
            if (polygonDiskDistance(body.rectangleCorners(at.pose), pedestrian, 0.35) <=
                config.pedestrianPassingDistance)
                fastestBeside = std::max(fastestBeside, at.v);
            loop.cycle({t, at.pose, at.kappa, at.v, at.a}, scans(t));
        }
        EXPECT_NEAR(loop.trajectory().stateAt(40.0).pose.x, GOAL_X, 1e-6) << limit;
        if (std::isfinite(limit))
            EXPECT_LE(fastestBeside, limit + 1e-6);
        else
            EXPECT_GT(fastestBeside, 2.5) << "the control: without the limit the car passes at cruise speed";
    }
}

namespace
{
    /** The known path whatever is asked, remembering the largest disk of the last replan problem. */
    struct DiskRecordingPlanner
    {
        std::shared_ptr<double> disk = std::make_shared<double>(-1.0);

        PlannedPath operator()(const PathRequest &request) const
        {
            for (const StaticObstacle &o : request.problem.staticObstacles)
                if (const auto *d = std::get_if<DiskObstacle>(&o))
                    *disk = std::max(*disk, d->radius);
            return {ScenarioPlanStatus::Solved, straightPath(request.problem.start.pose)};
        }
    };

    /** Where the car is after 40 s with the pedestrian standing \e offset beside the road's line. */
    double drivenPast(double offset, DiskRecordingPlanner planner = {})
    {
        ReplanningLoop loop(road(), ReplanningConfig(), 1, planner);
        EXPECT_TRUE(loop.initialize());
        drive(loop, 40.0, StandingPedestrian{offset});
        return loop.trajectory().stateAt(40.0).pose.x;
    }
} // namespace

TEST(ReplanningStates, APathThatKeepsOffAStandingTracksStandInCanBeTimed)
{
    // A replan gets a standing track as a static disk: a path the planner finds keeps the car's three
    // circles off it. The disk is grown as far as the timing's prediction of the track reaches, so such
    // a path can be timed: with the pedestrian standing on the road's line, the replans record the
    // disk's radius R; standing R + 5 cm beyond the circles' reach from the line, the car drives past
    // on the line. Control: at the fixed stoppedInflation's distance (radius 0.35 + 0.5 m) the timing
    // cannot pass, so a path round a disk grown only by stoppedInflation could not be driven.
    DiskRecordingPlanner recorder;
    EXPECT_LT(drivenPast(0.0, recorder), 25.0);
    const double grown = *recorder.disk;
    const double circles = CircleFootprint::circleRadius(road().vehicle.length, road().vehicle.width);
    ASSERT_GT(grown, 0.35 + ReplanningConfig().stoppedInflation) << "no replan, or grown by stoppedInflation only";
    EXPECT_NEAR(drivenPast(circles + grown + 0.05), GOAL_X, 1e-6);
    EXPECT_LT(drivenPast(circles + 0.35 + ReplanningConfig().stoppedInflation + 0.05), 25.0);
}

namespace
{
    /** A lane change of \e length from \e start (heading along x) by about \e offset across: one cubic
        curvature curve kappa = k (L^2 s - 3 L s^2 + 2 s^3) / L^3, whose heading is back to 0 at its end
        and whose offset is about k L^2 / 60. */
    CurveSegment laneChange(const PathNode &start, double offset, double length)
    {
        const double k = 60.0 * offset / (length * length);
        return {start, CubicCurvatureCurve(0.0, k / length, -3.0 * k / (length * length),
                                           2.0 * k / (length * length * length), length)};
    }

    /** \e segments, then straight on along x to \e x (one piece). */
    std::vector<CurveSegment> straightOnTo(std::vector<CurveSegment> segments, double x)
    {
        const PathNode end = segments.back().end();
        if (x > end.pose.x + 1e-9)
            segments.push_back({end, CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, x - end.pose.x)});
        return segments;
    }

    /** A planner that answers the first request with the known path, a request for a goal off the
        road's line (a refuge) with a lane change to its side and straight on to it, a request from off
        the line with a lane change back and straight on to the goal, each only from a start heading along
        the road with no curvature, and every other one (the road's goal from the road's line, a start
        in a lane change) with a timeout. */
    PathPlanner refugePlanner(int &calls)
    {
        constexpr double LANE_CHANGE = 12.0;
        return [&calls](const PathRequest &request)
        {
            ++calls;
            const Pose2 &from = request.problem.start.pose, &to = request.problem.goal.pose;
            const PathNode start{from, request.problem.start.kappa, 0.0};
            if (calls == 1)
                return PlannedPath{ScenarioPlanStatus::Solved, straightPath(from)};
            if (std::abs(to.y - from.y) > 1.0 && std::abs(from.theta) < 1e-3 && std::abs(start.kappa) < 1e-3)
                return PlannedPath{ScenarioPlanStatus::Solved,
                                   straightOnTo({laneChange(start, to.y - from.y, LANE_CHANGE)}, to.x)};
            return PlannedPath{ScenarioPlanStatus::Timeout, {}};
        };
    }

    /** One exact scan of a disk of radius 0.5 along the road's line from x = -40 at 5 m/s: faster than the car. */
    std::vector<timing::DetectionScan> diskFromBehind(double t)
    {
        return {standingDiskAt(t, -40.0 + 5.0 * t)};
    }
} // namespace

TEST(ReplanningStates, ACarFromBehindThatNoTimingOutrunsIsLetPastFromARefugeBesideTheRoad)
{
    // A disk comes up the road behind the car faster than the car can drive: no timing reaches the goal
    // ahead of it and standing anywhere on the line is in its way, so every replan is an escape, and the
    // planner finds no path along the road. With refuges, every other escape plans to a pose a lane's
    // width aside and on from there: the car pulls aside, the disk passes, the car goes on to the goal.
    // Without them (the control) it stays on the line and the disk runs into it. Judged on the exact
    // motion: the car's covering circles against the disk's true position every 0.05 s.
    for (const bool refuges : {true, false})
    {
        ReplanningConfig config = exactSensorConfig();
        config.escapeRefuges = refuges;
        int calls = 0;
        ReplanningLoop loop(road(), config, 1, refugePlanner(calls));
        ASSERT_TRUE(loop.initialize());
        // Driven at 10 Hz, the robot executing the trajectory exactly; its pose recorded every 0.05 s.
        const CircleFootprint footprint(road().vehicle.length, road().vehicle.width);
        double clearance = HUGE_VAL;
        bool pulledAside = false;
        for (int k = 0; k <= 800; ++k)
        {
            const double t = 0.05 * k;
            const CarState at = loop.trajectory().stateAt(t);
            const Eigen::Vector2d disk(-40.0 + 5.0 * t, 0.0);
            for (const Circle &c : footprint.circlesAt(at.pose))
                clearance = std::min(clearance, (c.centre - disk).norm() - c.radius - 0.5);
            if (k % 2 == 0)
            {
                const CycleReport r = loop.cycle({t, at.pose, at.kappa, at.v, at.a}, diskFromBehind(t));
                pulledAside = pulledAside || (r.escape && r.reason.find("refuge") != std::string::npos);
            }
        }
        const CarState end = loop.trajectory().stateAt(40.0);
        if (refuges)
        {
            EXPECT_TRUE(pulledAside);
            EXPECT_GT(clearance, 0.0) << "the disk passes the car pulled aside";
            EXPECT_NEAR(end.pose.x, GOAL_X, road().goal.positionTolerance);
            EXPECT_NEAR(end.pose.y, 0.0, road().goal.positionTolerance);
            EXPECT_EQ(end.v, 0.0);
        }
        else
        {
            EXPECT_FALSE(pulledAside);
            EXPECT_LT(clearance, 0.0) << "control: without a refuge the disk runs into the car";
        }
    }
}

namespace
{
    constexpr double SIDE_LANE = 7.0;

    /** The road with a side lane SIDE_LANE beside its line, long enough ahead for a car coming down the
        side lane from x = 120. */
    Scenario twoLaneRoad()
    {
        Scenario map = road();
        map.bounds = {-5.0, -12.0, 130.0, 12.0};
        return map;
    }

    /** Where the two disks of sideLaneTraffic() are at \e t. */
    Eigen::Vector2d oncomingOnTheLine(double t)
    {
        return {40.0 - 2.0 * t, 0.0};
    }
    Eigen::Vector2d oncomingInTheSideLane(double t)
    {
        return {120.0 - 3.0 * t, SIDE_LANE};
    }

    /** A disk of radius 0.5 coming along the road's line at 2 m/s, and a larger one (radius 1) down the
        side lane at 3 m/s, far behind it: it reaches where the car can step aside some 30 s from now. */
    std::vector<timing::DetectionScan> sideLaneTraffic(double t)
    {
        timing::DetectionScan scan;
        scan.t = t;
        const Eigen::Vector2d a = oncomingOnTheLine(t), b = oncomingInTheSideLane(t);
        scan.detections = {diskAt(a.x(), a.y(), 0.5), diskAt(b.x(), b.y(), 1.0)};
        return {scan};
    }

    /** The known path first; then, from the road's line, a lane change into the side lane and straight on
        along it; every other request times out. */
    PathPlanner sideLanePlanner()
    {
        return [calls = std::make_shared<int>(0)](const PathRequest &request)
        {
            const Pose2 &from = request.problem.start.pose;
            if (++*calls == 1)
                return PlannedPath{ScenarioPlanStatus::Solved, straightPath(from)};
            if (std::abs(from.y) < 0.5 && std::abs(from.theta) < 1e-3 && std::abs(request.problem.start.kappa) < 1e-3)
                return PlannedPath{ScenarioPlanStatus::Solved,
                                   straightOnTo({laneChange({from, 0.0, 0.0}, SIDE_LANE, 14.2)}, GOAL_X)};
            return PlannedPath{ScenarioPlanStatus::Timeout, {}};
        };
    }
} // namespace

TEST(ReplanningStates, AnEscapeThatPutsOffTheContactIsTakenThoughTheHorizonEndsDeeper)
{
    // The car stands at the start; a disk comes along the road's line at it (predicted to reach it in
    // about 15 s), and no timing passes it. The escape replans step into the side lane, down which a
    // larger disk comes some 30 s later: standing there, its predicted overlap late in the horizon is
    // deeper than the line disk's. By least clearance over the horizon alone (the default, the
    // control here) only a stop partway aside, still in the line disk's predicted sweep, beats braking,
    // and the disk runs into the car. With escapeContactGain 0.5 s a step aside that puts the first
    // contact off is taken, and the disk on the line passes. A car that may reverse compares by first
    // contact by default (reversingEscapeContactGain 0.5 s). Judged on the exact motion: the car's
    // covering circles against both disks' true positions every 0.05 s over 25 s.
    for (const auto &[gain, reverseSpeed] : {std::pair{0.5, 0.0}, {HUGE_VAL, 0.0}, {HUGE_VAL, 1.5}})
    {
        ReplanningConfig config = exactSensorConfig();
        config.escapeContactGain = gain;
        config.keepHorizon = 10.0; // an escape is judged to its stop in the side lane, not braked halfway
        Scenario map = twoLaneRoad();
        map.vehicle.maxReverseSpeed = reverseSpeed;
        ReplanningLoop loop(map, config, 1, sideLanePlanner());
        ASSERT_TRUE(loop.initialize());
        const CircleFootprint footprint(map.vehicle.length, map.vehicle.width);
        double line = HUGE_VAL, side = HUGE_VAL;
        bool escaped = false;
        for (int k = 0; k <= 500; ++k)
        {
            const double t = 0.05 * k;
            const CarState at = loop.trajectory().stateAt(t);
            for (const Circle &c : footprint.circlesAt(at.pose))
            {
                line = std::min(line, (c.centre - oncomingOnTheLine(t)).norm() - c.radius - 0.5);
                side = std::min(side, (c.centre - oncomingInTheSideLane(t)).norm() - c.radius - 1.0);
            }
            if (k % 2 == 0)
                escaped = loop.cycle({t, at.pose, at.kappa, at.v, at.a}, sideLaneTraffic(t)).escape || escaped;
        }
        EXPECT_GT(side, 0.0) << "gain " << gain << ", reverse speed " << reverseSpeed;
        if (gain < HUGE_VAL || reverseSpeed > 0.0)
        {
            EXPECT_TRUE(escaped) << reverseSpeed;
            EXPECT_GT(line, 0.0) << "the disk on the line passes the car stepped aside (reverse speed " << reverseSpeed
                                 << ")";
        }
        else
        {
            EXPECT_LT(line, 0.0) << "control: by least clearance the car stays or steps only partway aside, and "
                                    "the disk on the line runs into it";
        }
    }
}
