#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <variant>

#include <gtest/gtest.h>

#include "TrackingTestSupport.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    std::string dynamicDir()
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic";
    }

    /** A witness path piece: a straight (radius 0) or a circular arc of signed radius (> 0 turns left). */
    struct Piece
    {
        double length;
        double radius;
    };

    /**
     * Proof that a scenario can be driven: a path of straights and arcs (radius >= 4 m) and a speed
     * profile "stand at the start until waitUntil, accelerate at max_accel to cruise, keep cruise".
     * mustYield: the same path (or naivePieces) driven at once at full speed collides, so the scenario really asks
     * for waiting, following or yielding. startSafe: the ego's start footprint is never touched,
     * so waiting there is always safe.
     */
    struct Witness
    {
        std::vector<Piece> pieces;
        double waitUntil;
        double cruise;
        bool mustYield;
        bool startSafe;
        /** The path of the mustYield test when it is not \e pieces (e.g. Bypass's centre line). */
        std::vector<Piece> naivePieces{};
    };

    double sCurveAngle(double lateral, double radius)
    {
        return std::acos(1.0 - lateral / (2.0 * radius));
    }

    const std::map<std::string, Witness> &witnesses()
    {
        static const double lc = 8.0 * sCurveAngle(4.0, 8.0);   // 4 m lane change, R = 8 m arcs
        static const double by = 8.0 * sCurveAngle(1.5, 8.0);   // 1.5 m shift right
        static const double wt = 8.0 * sCurveAngle(2.5, 8.0);   // 2.5 m shift left
        static const double lcLong = 16.0 * std::sin(lc / 8.0); // longitudinal length of one S-curve
        static const double byLong = 16.0 * std::sin(by / 8.0);
        static const double wtLong = 16.0 * std::sin(wt / 8.0);
        static const double bo = 8.0 * sCurveAngle(5.0, 8.0); // 5 m shift left, into the passage
        static const double boLong = 16.0 * std::sin(bo / 8.0);
        static const std::map<std::string, Witness> w{
            {"cross", {{{19.5, 0.0}, {2.5 * M_PI, 5.0}, {19.5, 0.0}}, 4.0, 3.0, true, true}},
            {"overtake",
             {{{3.0, 0.0}, {lc, 8.0}, {lc, -8.0}, {23.1, 0.0}, {lc, -8.0}, {lc, 8.0}, {60.0 - 26.1 - 2 * lcLong, 0.0}},
              0.0,
              3.0,
              true,
              true,
              {{60.0, 0.0}}}},
            {"bypass",
             {{{2.0, 0.0}, {by, -8.0}, {by, 8.0}, {30.0, 0.0}, {by, 8.0}, {by, -8.0}, {18.0 - 2 * byLong, 0.0}},
              0.0,
              3.0,
              true,
              false,
              {{50.0, 0.0}}}},
            {"follow", {{{58.0, 0.0}}, 0.0, 1.4, true, true}},
            {"wait", {{{4.0, 0.0}, {wt, 8.0}, {wt, -8.0}, {54.0 - wtLong, 0.0}}, 25.0, 3.0, true, true}},
            {"blocked", {{{50.0, 0.0}}, 8.0, 3.0, true, true}},
            {"pedestrian", {{{45.0, 0.0}}, 3.0, 3.0, true, true}},
            // Waiting at the start until the car that comes through the passage has left it and turned off.
            {"back_out",
             {{{2.0, 0.0}, {bo, 8.0}, {bo, -8.0}, {55.0 - wtLong + 6.0 - boLong, 0.0}, {wt, -8.0}, {wt, 8.0}},
              42.0,
              3.0,
              true,
              true}},
        };
        return w;
    }

    Pose2 poseAlong(const Pose2 &start, const std::vector<Piece> &pieces, double s)
    {
        Pose2 p = start;
        for (const Piece &piece : pieces)
        {
            const double d = std::min(s, piece.length);
            if (piece.radius == 0.0)
                p = compose(p, {d, 0.0, 0.0});
            else
            {
                const double k = 1.0 / piece.radius;
                p = compose(p, {std::sin(k * d) / k, (1.0 - std::cos(k * d)) / k, k * d});
            }
            s -= d;
            if (s <= 0.0)
                break;
        }
        return p;
    }

    double pathLength(const std::vector<Piece> &pieces)
    {
        double l = 0.0;
        for (const Piece &p : pieces)
            l += p.length;
        return l;
    }

    /** Arc length driven at time t: stand until waitUntil, then accelerate at \e a to \e cruise. */
    double arcLengthAt(double t, double waitUntil, double cruise, double a)
    {
        const double tau = t - waitUntil;
        if (tau <= 0.0)
            return 0.0;
        const double tAcc = cruise / a;
        return tau < tAcc ? 0.5 * a * tau * tau : 0.5 * a * tAcc * tAcc + cruise * (tau - tAcc);
    }

    /** Exact distance of a moving obstacle's footprint at time t to a polygon (e.g. the ego rectangle). */
    double obstacleDistance(const MovingObstacle &o, double t, PolygonView polygon)
    {
        const Pose2 p = o.trajectory.poseAt(t);
        if (o.shape.type == ObstacleShape::Type::Disk)
            return polygonDiskDistance(polygon, {p.x, p.y}, o.shape.radius);
        return polygonPolygonDistance(orientedRectangle(p, o.shape.length, o.shape.width), polygon);
    }

    /** Exact distance of a moving obstacle at time t to the scenario's static obstacles (disks and polygons only). */
    double staticDistance(const MovingObstacle &o, double t, const Scenario &s)
    {
        double best = INFINITY;
        const Pose2 p = o.trajectory.poseAt(t);
        for (const StaticObstacle &so : s.staticObstacles)
        {
            if (const auto *poly = std::get_if<PolygonObstacle>(&so))
                best = std::min(best, obstacleDistance(o, t, poly->vertices));
            else if (const auto *d = std::get_if<DiskObstacle>(&so))
                best = std::min(best, o.shape.type == ObstacleShape::Type::Disk
                                          ? diskDiskDistance({p.x, p.y}, o.shape.radius, d->centre, d->radius)
                                          : polygonDiskDistance(orientedRectangle(p, o.shape.length, o.shape.width),
                                                                d->centre, d->radius));
            else
                ADD_FAILURE() << "dynamic scenarios use disks and polygons only";
        }
        return best;
    }

    std::vector<std::filesystem::path> scenarioFiles()
    {
        std::vector<std::filesystem::path> files;
        for (const auto &entry : std::filesystem::directory_iterator(dynamicDir()))
            if (entry.path().extension() == ".json")
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        return files;
    }

    /** Minimum ego-to-moving-obstacle distance when driving the witness path with the given profile. */
    double drive(const Scenario &s, const std::vector<Piece> &pieces, double waitUntil, double cruise, double *arrival)
    {
        const double length = pathLength(pieces);
        double minDist = INFINITY;
        for (int k = 0;; ++k)
        {
            const double t = 0.02 * k;
            const double sNow = std::min(length, arcLengthAt(t, waitUntil, cruise, s.vehicle.maxAccel));
            const RectangleCorners ego =
                orientedRectangle(poseAlong(s.start.pose, pieces, sNow), s.vehicle.length, s.vehicle.width);
            for (const MovingObstacle &o : s.movingObstacles)
                minDist = std::min(minDist, obstacleDistance(o, t, ego));
            if (sNow >= length)
            {
                *arrival = t;
                return minDist;
            }
        }
    }
} // namespace

TEST(DynamicScenarios, EveryFileLoadsWithDefaultsAndClearStartAndGoal)
{
    const std::vector<std::filesystem::path> files = scenarioFiles();
    EXPECT_EQ(files.size(), 8u);
    for (const auto &path : files)
    {
        SCOPED_TRACE(path.string());
        Scenario s;
        ASSERT_NO_THROW(s = loadScenario(path.string()));
        EXPECT_EQ(s.name, path.stem().string());
        EXPECT_EQ(witnesses().count(s.name), 1u) << "every shipped scenario has a witness";
        EXPECT_FALSE(s.description.empty());
        const VehicleParams &v = s.vehicle;
        EXPECT_EQ(v.length, 4.0);
        EXPECT_EQ(v.width, 1.8);
        EXPECT_EQ(v.maxCurvature, 0.25);
        EXPECT_EQ(v.maxCurvatureRate, 0.15);
        EXPECT_EQ(v.maxSpeed, 3.0);
        EXPECT_EQ(v.maxAccel, 1.0);
        EXPECT_EQ(v.maxReverseSpeed, s.name == "back_out" ? 1.5 : 0.0); // the one that must back out
        EXPECT_EQ(s.sensing.rateHz, 10.0);
        EXPECT_GE(s.movingObstacles.size(), 1u);
        EXPECT_FALSE(s.staticObstacles.empty()) << "roads are built with polygons";
        for (const Pose2 &pose : {s.start.pose, s.goal.pose})
        {
            const RectangleCorners r = orientedRectangle(pose, v.length, v.width);
            EXPECT_TRUE(rectangleInsideBounds(r, s.bounds));
            EXPECT_GE(rectangleStaticClearance(r, s), 0.5);
        }
    }
}

// Scripted paths never touch static obstacles: exact footprint distances every 20 ms stay above
// 0.3 m, more than any obstacle point moves in 20 ms (<= 3.5 m/s translation plus rotation), so the
// continuous motion is clear too.
TEST(DynamicScenarios, MovingObstaclesStayClearOfStaticObstacles)
{
    for (const auto &path : scenarioFiles())
    {
        SCOPED_TRACE(path.string());
        const Scenario s = loadScenario(path.string());
        for (const MovingObstacle &o : s.movingObstacles)
        {
            const double t0 = o.trajectory.waypoints().front().t, t1 = o.trajectory.waypoints().back().t;
            double minDist = INFINITY, maxStep = 0.0;
            const double reach =
                o.shape.type == ObstacleShape::Type::Disk ? 0.0 : 0.5 * std::hypot(o.shape.length, o.shape.width);
            for (double t = t0; t <= t1 + 0.02; t += 0.02)
            {
                minDist = std::min(minDist, staticDistance(o, t, s));
                const Pose2 a = o.trajectory.poseAt(t), b = o.trajectory.poseAt(t + 0.02);
                maxStep = std::max(maxStep, std::hypot(b.x - a.x, b.y - a.y) +
                                                reach * std::abs(angleDifference(b.theta, a.theta)));
            }
            EXPECT_GT(minDist, 0.3) << o.id;
            EXPECT_LT(maxStep, minDist) << o.id;
            RecordProperty(s.name + "_" + o.id + "_static_clearance", std::to_string(minDist));
        }
    }
}

// Each scenario is solvable with the car's limits: a witness path (radius >= 4 m) clear of static
// obstacles by >= 0.5 m, driven after waiting, stays >= 0.5 m from every moving obstacle's exact
// footprint until it reaches the goal within the time limit; and driving it at once at full speed
// collides where the scenario is meant to force waiting or following.
TEST(DynamicScenarios, SolvableByWaitingOrYieldingWithTheMinimumTurningRadius)
{
    for (const auto &path : scenarioFiles())
    {
        const Scenario s = loadScenario(path.string());
        SCOPED_TRACE(s.name);
        ASSERT_EQ(witnesses().count(s.name), 1u);
        const Witness &w = witnesses().at(s.name);
        for (const Piece &p : w.pieces)
            ASSERT_TRUE(p.radius == 0.0 || std::abs(p.radius) >= 1.0 / s.vehicle.maxCurvature);
        ASSERT_LE(w.cruise, s.vehicle.maxSpeed);
        const double length = pathLength(w.pieces);
        double minStatic = INFINITY;
        for (double sv = 0.0; sv <= length; sv += 0.02)
        {
            const RectangleCorners r =
                orientedRectangle(poseAlong(s.start.pose, w.pieces, sv), s.vehicle.length, s.vehicle.width);
            ASSERT_TRUE(rectangleInsideBounds(r, s.bounds)) << sv;
            minStatic = std::min(minStatic, rectangleStaticClearance(r, s, 10.0));
        }
        EXPECT_GE(minStatic, 0.5);
        const Pose2 end = poseAlong(s.start.pose, w.pieces, length);
        EXPECT_LT(std::hypot(end.x - s.goal.pose.x, end.y - s.goal.pose.y), 1e-6);
        EXPECT_LT(std::abs(angleDifference(end.theta, s.goal.pose.theta)), 1e-6);

        double arrival = 0.0;
        const double minDynamic = drive(s, w.pieces, w.waitUntil, w.cruise, &arrival);
        EXPECT_GE(minDynamic, 0.5);
        EXPECT_LE(arrival, s.timeLimit);
        double rushArrival = 0.0;
        const double rush =
            drive(s, w.naivePieces.empty() ? w.pieces : w.naivePieces, 0.0, s.vehicle.maxSpeed, &rushArrival);
        if (w.mustYield)
        {
            EXPECT_EQ(rush, 0.0) << "driving at once at full speed must collide";
        }
        if (w.startSafe)
        {
            const RectangleCorners startRect = orientedRectangle(s.start.pose, s.vehicle.length, s.vehicle.width);
            for (const MovingObstacle &o : s.movingObstacles)
                for (double t = 0.0; t <= s.timeLimit; t += 0.02)
                    ASSERT_GE(obstacleDistance(o, t, startRect), 0.5) << o.id << " at t = " << t;
        }
        RecordProperty(s.name + "_witness_clearance", std::to_string(minDynamic));
        RecordProperty(s.name + "_witness_arrival", std::to_string(arrival));
    }
}

// The tracker follows every scripted obstacle of every scenario with the scenario's sensing model:
// no target goes untracked once seen for 1 s, and the predictions cover the truth at 1-3 s.
TEST(DynamicScenarios, TrackerFollowsTheScriptedObstacles)
{
    for (const auto &path : scenarioFiles())
    {
        const Scenario s = loadScenario(path.string());
        SCOPED_TRACE(s.name);
        DetectorConfig dc;
        dc.positionNoiseStd = s.sensing.positionNoiseStd;
        RunSettings rs;
        rs.t1 = s.timeLimit;
        rs.rateHz = s.sensing.rateHz;
        int samples = 0, covered = 0, untracked = 0, swaps = 0;
        for (std::uint64_t k = 0; k < 5; ++k)
        {
            const TrackingStats st =
                runTracking(s.movingObstacles, dc, TrackerConfig::fromSensing(s.sensing), s.sensing.seed + k, rs);
            samples += st.predictionSamples;
            covered += st.predictionCovered;
            untracked += st.untrackedTargetScans;
            swaps += st.swaps;
        }
        EXPECT_EQ(swaps, 0);
        EXPECT_LE(untracked, 5) << "a few scans after a standing start at most";
        ASSERT_GT(samples, 0);
        EXPECT_GE(static_cast<double>(covered) / samples, 0.95);
    }
}

// The pedestrian is hidden by the parked van from the ego's start at first (the robustness case of
// an obstacle appearing late from behind a static obstacle), then seen and confirmed within 5 scans.
TEST(DynamicScenarios, PedestrianAppearsFromBehindTheVan)
{
    const Scenario s = loadScenario(dynamicDir() + "/pedestrian.json");
    Detector det(s.movingObstacles, DetectorConfig());
    det.setOccluders(s.staticObstacles);
    const Eigen::Vector2d sensor(s.start.pose.x, s.start.pose.y);
    MultiTargetTracker tracker(TrackerConfig::fromSensing(s.sensing));
    std::mt19937_64 rng(s.sensing.seed);
    double firstSeen = NAN, confirmed = NAN;
    for (int k = 0; k <= 100; ++k)
    {
        const double t = 0.1 * k;
        const DetectionScan scan = det.detect(t, rng, sensor);
        if (!scan.detections.empty() && std::isnan(firstSeen))
            firstSeen = t;
        tracker.processScan(scan);
        if (!tracker.confirmedTracks().empty() && std::isnan(confirmed))
            confirmed = t;
    }
    ASSERT_FALSE(std::isnan(firstSeen));
    EXPECT_GT(firstSeen, 1.0) << "hidden at first";
    ASSERT_FALSE(std::isnan(confirmed));
    EXPECT_LE(std::round((confirmed - firstSeen) * 10.0) + 1.0, 5.0);
}
