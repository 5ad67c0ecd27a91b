// Generated traffic scenarios over many seeds: valid files (the parser reads back what the writer
// wrote), every layout and 1-8 movers, and the promise that makes each solvable, checked by brute
// force independently of the generator: the witness route keeps its half width clear of the static
// obstacles, no mover ever touches the start footprint, and from clearFrom on no mover touches any
// disk of the route's half width along the centreline.
#include <cmath>
#include <set>
#include <variant>

#include <gtest/gtest.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/GeneratedTraffic.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"

using namespace lastmile;

namespace
{
    constexpr int SEEDS = 150;

    /** The centreline sampled every \e step metres (vertices included). */
    std::vector<Eigen::Vector2d> densify(const std::vector<Eigen::Vector2d> &line, double step)
    {
        std::vector<Eigen::Vector2d> pts{line.front()};
        for (std::size_t i = 1; i < line.size(); ++i)
        {
            const int n = std::max(1, static_cast<int>(std::ceil((line[i] - line[i - 1]).norm() / step)));
            for (int k = 1; k <= n; ++k)
                pts.push_back(line[i - 1] + (line[i] - line[i - 1]) * (static_cast<double>(k) / n));
        }
        return pts;
    }

    /** Distance from the exact shape of \e o at time t to the disk (c, r). */
    double moverDiskDistance(const MovingObstacle &o, double t, const Eigen::Vector2d &c, double r)
    {
        const Pose2 p = o.trajectory.poseAt(t);
        if (o.shape.type == ObstacleShape::Type::Disk)
            return diskDiskDistance({p.x, p.y}, o.shape.radius, c, r);
        return polygonDiskDistance(orientedRectangle(p, o.shape.length, o.shape.width), c, r);
    }

    double moverRectangleDistance(const MovingObstacle &o, double t, const RectangleCorners &rect)
    {
        const Pose2 p = o.trajectory.poseAt(t);
        if (o.shape.type == ObstacleShape::Type::Disk)
            return polygonDiskDistance(rect, {p.x, p.y}, o.shape.radius);
        return polygonPolygonDistance(rect, orientedRectangle(p, o.shape.length, o.shape.width));
    }

    double staticDiskDistance(const StaticObstacle &s, const Eigen::Vector2d &c, double r)
    {
        if (const auto *d = std::get_if<DiskObstacle>(&s))
            return diskDiskDistance(d->centre, d->radius, c, r);
        return polygonDiskDistance(std::get<PolygonObstacle>(s).vertices, c, r);
    }
} // namespace

TEST(GeneratedTraffic, FilesReadBackAndEveryLayoutAndMoverCountOccurs)
{
    std::set<TrafficLayout> layouts;
    std::set<std::size_t> counts;
    for (int seed = 1; seed <= SEEDS; ++seed)
    {
        const TrafficScenario t = makeTrafficScenario(static_cast<std::uint64_t>(seed));
        layouts.insert(t.layout);
        counts.insert(t.scenario.movingObstacles.size());
        const std::string text = formatScenarioJson(t.scenario);
        Scenario back;
        ASSERT_NO_THROW(back = parseScenario(text, t.scenario.name, ".")) << text;
        EXPECT_EQ(formatScenarioJson(back), text) << "seed " << seed; // the writer writes what it read
        EXPECT_EQ(formatScenarioJson(makeTrafficScenario(static_cast<std::uint64_t>(seed)).scenario), text);
        EXPECT_GE(t.scenario.movingObstacles.size(), static_cast<std::size_t>(GeneratedTraffic::MIN_MOVERS));
        EXPECT_LE(t.scenario.movingObstacles.size(), static_cast<std::size_t>(GeneratedTraffic::MAX_MOVERS));
    }
    EXPECT_EQ(layouts.size(), static_cast<std::size_t>(TRAFFIC_LAYOUT_COUNT));
    EXPECT_GE(counts.size(), 6u); // the counts spread over 1..8
}

TEST(GeneratedTraffic, WitnessRouteIsClearOfStaticObstaclesAndInsideTheBounds)
{
    for (int seed = 1; seed <= SEEDS; ++seed)
    {
        const TrafficScenario t = makeTrafficScenario(static_cast<std::uint64_t>(seed));
        const Scenario &sc = t.scenario;
        const double half = t.route.halfWidth;
        EXPECT_GE(half, CircleFootprint(sc.vehicle.length, sc.vehicle.width).radius());
        for (const Eigen::Vector2d &c : densify(t.route.centreline, 0.1))
        {
            EXPECT_GE(c.x() - half, sc.bounds.xmin - 1e-9) << sc.name;
            EXPECT_LE(c.x() + half, sc.bounds.xmax + 1e-9) << sc.name;
            EXPECT_GE(c.y() - half, sc.bounds.ymin - 1e-9) << sc.name;
            EXPECT_LE(c.y() + half, sc.bounds.ymax + 1e-9) << sc.name;
            for (const StaticObstacle &s : sc.staticObstacles)
                ASSERT_GT(staticDiskDistance(s, c, half), 0.0) << sc.name << " at " << c.transpose();
        }
        EXPECT_LE((t.route.centreline.front() - Eigen::Vector2d(sc.start.pose.x, sc.start.pose.y)).norm(), 1e-9);
        EXPECT_LE((t.route.centreline.back() - Eigen::Vector2d(sc.goal.pose.x, sc.goal.pose.y)).norm(), 1e-9);
    }
}

// Also the control: clearFrom is tight, not merely late: in most scenarios with a mover in the
// corridor some mover still touches a route disk in the 3 s before clearFrom.
TEST(GeneratedTraffic, WaitingAtTheStartThenFollowingTheRouteMeetsNoMover)
{
    const auto touches = [](const MovingObstacle &o, double time, const std::vector<Eigen::Vector2d> &route, double r)
    {
        for (const Eigen::Vector2d &c : route)
            if (moverDiskDistance(o, time, c, r) <= 0.0)
                return true;
        return false;
    };
    int withTraffic = 0, tight = 0;
    for (int seed = 1; seed <= SEEDS; ++seed)
    {
        const TrafficScenario t = makeTrafficScenario(static_cast<std::uint64_t>(seed));
        const Scenario &sc = t.scenario;
        const RectangleCorners start = orientedRectangle(sc.start.pose, sc.vehicle.length, sc.vehicle.width);
        const std::vector<Eigen::Vector2d> route = densify(t.route.centreline, 0.5);
        const double clear = t.route.clearFrom, half = t.route.halfWidth;
        EXPECT_GE(sc.timeLimit, clear) << sc.name;
        bool touchedLate = false;
        for (const MovingObstacle &o : sc.movingObstacles)
        {
            for (double time = 0.0; time <= sc.timeLimit; time += 0.02)
                ASSERT_GT(moverRectangleDistance(o, time, start), 0.0) << sc.name << " " << o.id << " t " << time;
            for (double time = clear; time <= sc.timeLimit; time += 0.1)
                ASSERT_FALSE(touches(o, time, route, half)) << sc.name << " " << o.id << " t " << time;
            for (double time = std::max(0.0, clear - 3.0); time < clear && !touchedLate; time += 0.1)
                touchedLate = touches(o, time, route, half);
        }
        withTraffic += clear > 0.0;
        tight += touchedLate;
    }
    EXPECT_GT(withTraffic, SEEDS / 2);
    EXPECT_GE(2 * tight, withTraffic);
}

// Cars face the way they drive (forward, or backwards when they back): measured by finite
// differences of the scripted poses, the distance a box mover covers while its heading is more than
// 0.3 rad off its line of motion is at most 1 m per waypoint (the turn at the start of a leg). The
// broken variant, a heading that turns linearly along a whole leg, drives most of its legs crabwise.
TEST(GeneratedTraffic, CarsFaceTheWayTheyDrive)
{
    constexpr double DT = 0.02;
    int cars = 0;
    for (int seed = 1; seed <= SEEDS; ++seed)
    {
        const TrafficScenario t = makeTrafficScenario(static_cast<std::uint64_t>(seed));
        for (const MovingObstacle &o : t.scenario.movingObstacles)
        {
            if (o.shape.type != ObstacleShape::Type::Box)
                continue;
            ++cars;
            const auto &waypoints = o.trajectory.waypoints();
            double crabbing = 0.0;
            for (double time = waypoints.front().t; time + DT <= waypoints.back().t; time += DT)
            {
                const Pose2 a = o.trajectory.poseAt(time), b = o.trajectory.poseAt(time + DT);
                const double step = std::hypot(b.x - a.x, b.y - a.y);
                if (step < 1e-6)
                    continue;
                const double off = std::abs(angleDifference(std::atan2(b.y - a.y, b.x - a.x), a.theta));
                if (std::min(off, M_PI - off) > 0.3)
                    crabbing += step;
            }
            EXPECT_LE(crabbing, 1.0 * static_cast<double>(waypoints.size()) + 0.1)
                << t.scenario.name << " " << o.id << ": " << crabbing << " m crabwise";
        }
    }
    EXPECT_GT(cars, SEEDS / 2);
}
