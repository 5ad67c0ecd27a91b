// The trajectory judge against trajectories built here in closed form: a valid drive passes, and each
// kind of broken variant (a corner clipped by 1 cm, 1 % over a limit, a teleport, a heading or curvature
// jump, a missed goal) is caught, while the same variant 1 cm on the safe side passes.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>
#include <unistd.h>

#include "TrajectoryJudge.h"

using namespace lastmile;
using lastmile::test::firstTrajectoryViolation;

namespace
{
    /** The closed-form path: pose and curvature at arc length s. */
    struct PathPoint
    {
        Pose2 pose;
        double kappa;
    };
    using PathFunction = std::function<PathPoint(double s)>;

    PathFunction straight()
    {
        return [](double s) { return PathPoint{{s, 0.0, 0.0}, 0.0}; };
    }

    /** A circular arc of curvature k from (0, 0, 0). */
    PathFunction arc(double k)
    {
        return [k](double s) { return PathPoint{{std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s}, k}; };
    }

    /**
     * Rest-to-rest drive of length \e length along \e path at peak speed min(vmax, sqrt(amax L)) with
     * |a| = amax, after standing \e wait seconds; rows every 0.02 s (and at the end).
     */
    Trajectory drive(const PathFunction &path, double length, double vmax, double amax, double wait = 0.0)
    {
        const double vp = std::min(vmax, std::sqrt(amax * length));
        const double ta = vp / amax, cruise = (length - vp * ta) / vp, total = 2.0 * ta + cruise;
        const auto state = [&](double t, double &s, double &v, double &a)
        {
            if (t < ta)
            {
                a = amax;
                v = amax * t;
                s = 0.5 * amax * t * t;
            }
            else if (t < ta + cruise)
            {
                a = 0.0;
                v = vp;
                s = 0.5 * vp * ta + vp * (t - ta);
            }
            else
            {
                const double r = std::max(0.0, total - t);
                a = -amax;
                v = amax * r;
                s = length - 0.5 * amax * r * r;
            }
        };
        Trajectory out;
        const int n = static_cast<int>(std::ceil((wait + total) / 0.02));
        for (int k = 0; k <= n; ++k)
        {
            const double t = std::min(wait + total, 0.02 * k);
            TrajectorySample r;
            r.t = t;
            if (t >= wait)
                state(t - wait, r.s, r.v, r.a);
            if (k == n)
                r.v = r.a = 0.0;
            const PathPoint p = path(r.s);
            r.x = p.pose.x;
            r.y = p.pose.y;
            r.theta = p.pose.theta;
            r.kappa = p.kappa;
            out.push_back(r);
        }
        return out;
    }

    /** An empty world round the drive, the default car, the goal at the drive's end. */
    Scenario worldFor(const Trajectory &t)
    {
        Scenario sc;
        sc.bounds = {-20.0, -20.0, 40.0, 40.0};
        sc.vehicle.maxCurvatureRate = 0.15;
        sc.start.kappa = t.front().kappa;
        sc.goal.pose = {t.back().x, t.back().y, t.back().theta};
        return sc;
    }

    /** The front-left corner of the car at the last row, and the outward diagonal there. */
    Eigen::Vector2d lastFrontLeftCorner(const Trajectory &t, const VehicleParams &v, Eigen::Vector2d &outward)
    {
        const TrajectorySample &r = t.back();
        const Eigen::Vector2d u(std::cos(r.theta), std::sin(r.theta)), n(-u.y(), u.x());
        outward = (u + n).normalized();
        return Eigen::Vector2d(r.x, r.y) + 0.5 * v.length * u + 0.5 * v.width * n;
    }

    bool contains(const std::string &text, const std::string &part)
    {
        return text.find(part) != std::string::npos;
    }
} // namespace

TEST(TrajectoryJudge, ValidDrivesPass)
{
    for (const double wait : {0.0, 1.5})
    {
        const Trajectory line = drive(straight(), 20.0, 3.0, 1.0, wait);
        EXPECT_EQ(firstTrajectoryViolation(worldFor(line), line), "") << wait;
        const Trajectory bend = drive(arc(0.2), 12.0, 3.0, 1.0, wait);
        EXPECT_EQ(firstTrajectoryViolation(worldFor(bend), bend), "") << wait;
    }
}

// A disk, a polygon, a points obstacle and an occupied grid cell each touch the last pose's front-left
// corner from outside: 1 cm clear passes, 1 cm into the corner is caught (the first two at the exact
// distance the judge also reports).
TEST(TrajectoryJudge, StaticObstacleClippingACornerBy1cmIsCaught)
{
    const Trajectory t = drive(arc(0.2), 12.0, 3.0, 1.0);
    for (const int kind : {0, 1, 2, 3})
        for (const double gap : {0.01, -0.01})
        {
            Scenario sc = worldFor(t);
            Eigen::Vector2d out;
            const Eigen::Vector2d corner = lastFrontLeftCorner(t, sc.vehicle, out);
            const Eigen::Vector2d near = corner + gap * out;
            if (kind == 0)
                sc.staticObstacles.emplace_back(DiskObstacle{near + 0.3 * out, 0.3});
            else if (kind == 1)
            {
                // A thin triangle pointing at the corner: its tip is its nearest point.
                const Eigen::Vector2d side = 0.3 * Eigen::Vector2d(-out.y(), out.x());
                sc.staticObstacles.emplace_back(PolygonObstacle{{near, near + out + side, near + out - side}});
            }
            else if (kind == 2)
                sc.staticObstacles.emplace_back(PointsObstacle{0.05, {near + 0.05 * out}});
            else
            {
                // A 0.1 m grid whose one occupied cell has its nearest corner at 'near'.
                OccupancyGridObstacle g;
                g.resolution = 0.1;
                g.cols = g.rows = 200;
                g.occupied.assign(200 * 200, 0);
                const double sx = out.x() > 0 ? 0.0 : -0.1, sy = out.y() > 0 ? 0.0 : -0.1;
                g.origin = near + Eigen::Vector2d(sx, sy) - Eigen::Vector2d(10.0, 10.0);
                g.occupied[100 * 200 + 100] = 1;
                sc.staticObstacles.emplace_back(g);
            }
            const std::string verdict = firstTrajectoryViolation(sc, t);
            SCOPED_TRACE("obstacle kind " + std::to_string(kind) + ", gap " + std::to_string(gap));
            if (gap > 0.0)
            {
                EXPECT_EQ(verdict, "");
                if (kind < 3)
                {
                    EXPECT_NEAR(test::minimumRowClearance(sc, t), gap, 1e-9);
                }
            }
            else
                EXPECT_TRUE(contains(verdict, "static obstacle 0")) << verdict;
        }
}

// The judge looks only at occupied cells that border free ones, plus the cell under the car's centre:
// a drive wholly inside a 40 x 10 m occupied block (never near its border) is still in collision, and a
// block 1 cm beyond the last pose's front bumper is clear.
TEST(TrajectoryJudge, CarInsideAnOccupiedBlockOfGridCellsIsCaught)
{
    const Trajectory t = drive(straight(), 20.0, 3.0, 1.0);
    for (const bool inside : {true, false})
    {
        Scenario sc = worldFor(t);
        OccupancyGridObstacle g;
        g.resolution = 0.1;
        g.cols = 400;
        g.rows = 100;
        g.occupied.assign(400 * 100, 1);
        g.origin =
            inside ? Eigen::Vector2d(-10.0, -5.0) : Eigen::Vector2d(t.back().x + 0.5 * sc.vehicle.length + 0.01, -5.0);
        sc.staticObstacles.emplace_back(g);
        const std::string verdict = firstTrajectoryViolation(sc, t);
        if (inside)
            EXPECT_TRUE(contains(verdict, "static obstacle 0")) << verdict;
        else
            EXPECT_EQ(verdict, "");
    }
}

// A fast disk crosses just ahead of the car while it waits: at every row it is more than 3 cm away, so
// only the proof between rows sees it clip the front edge by 1 cm (a judge that checks the rows alone,
// tried by hand, passes it). The control 1 cm farther passes.
TEST(TrajectoryJudge, MovingObstacleClippingBetweenRowsIsCaught)
{
    const Trajectory t = drive(straight(), 20.0, 3.0, 1.0, 1.0); // rows every 0.02 s while waiting
    for (const double gap : {0.01, -0.01})
    {
        Scenario sc = worldFor(t);
        MovingObstacle o;
        o.id = "runner";
        o.shape = ObstacleShape::disk(0.1);
        const double x = 0.5 * sc.vehicle.length + 0.1 + gap;
        // Crosses y = 0 at t = 0.51 s (between the rows at 0.50 and 0.52) at 150 m/s, heading -y: at the
        // rows it is 1.5 m to either side.
        o.trajectory = ScriptedTrajectory({{0.51 - 1.0, {x, 150.0, -M_PI / 2}}, {0.51 + 1.0, {x, -150.0, -M_PI / 2}}});
        sc.movingObstacles.push_back(o);
        const std::string verdict = firstTrajectoryViolation(sc, t);
        EXPECT_GT(test::minimumRowClearance(sc, t), 0.03) << "the rows alone do not show it";
        if (gap > 0.0)
            EXPECT_EQ(verdict, "");
        else
            EXPECT_TRUE(contains(verdict, "moving obstacle 'runner'")) << verdict;
    }
}

TEST(TrajectoryJudge, BoundsAreClosedAndLeavingThemBy1cmIsCaught)
{
    const Trajectory t = drive(straight(), 20.0, 3.0, 1.0);
    Scenario sc = worldFor(t);
    sc.bounds.xmax = t.back().x + 0.5 * sc.vehicle.length; // the front touches the edge
    EXPECT_EQ(firstTrajectoryViolation(sc, t), "");
    sc.bounds.xmax -= 0.01;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, t), "the bounds")) << firstTrajectoryViolation(sc, t);
}

// 1 % over each limit is caught: the speed (in the v column, or in s advancing faster than v says), the
// acceleration, the curvature and the curvature rate.
TEST(TrajectoryJudge, OnePercentOverALimitIsCaught)
{
    const Trajectory ok = drive(straight(), 30.0, 3.0, 1.0);
    const Scenario sc = worldFor(ok);
    const Trajectory fast = drive(straight(), 30.0, 3.03, 1.0);
    EXPECT_TRUE(contains(firstTrajectoryViolation(worldFor(fast), fast), "above max_speed"))
        << firstTrajectoryViolation(worldFor(fast), fast);
    Trajectory sneaky = fast;
    for (TrajectorySample &r : sneaky)
        r.v = std::min(r.v, 3.0);
    EXPECT_NE(firstTrajectoryViolation(worldFor(sneaky), sneaky), "");

    const Trajectory hard = drive(straight(), 30.0, 3.0, 1.01);
    EXPECT_TRUE(contains(firstTrajectoryViolation(worldFor(hard), hard), "max_accel"))
        << firstTrajectoryViolation(worldFor(hard), hard);

    const Trajectory tight = drive(arc(0.25 * 1.01), 10.0, 3.0, 1.0);
    EXPECT_TRUE(contains(firstTrajectoryViolation(worldFor(tight), tight), "max_curvature"))
        << firstTrajectoryViolation(worldFor(tight), tight);
    const Trajectory limit = drive(arc(0.25), 10.0, 3.0, 1.0);
    EXPECT_EQ(firstTrajectoryViolation(worldFor(limit), limit), "");

    // A clothoid at 1.01 x the curvature rate (headings and positions integrated finely here).
    for (const double rate : {0.15, 0.15 * 1.01})
    {
        const PathFunction clothoid = [rate](double s)
        {
            double x = 0.0, y = 0.0;
            const int n = 2000;
            for (int i = 0; i < n; ++i)
            {
                const double m = s * (i + 0.5) / n, th = 0.5 * rate * m * m;
                x += s / n * std::cos(th);
                y += s / n * std::sin(th);
            }
            return PathPoint{{x, y, 0.5 * rate * s * s}, rate * s};
        };
        const Trajectory t = drive(clothoid, 1.6, 3.0, 1.0);
        const std::string verdict = firstTrajectoryViolation(worldFor(t), t);
        if (rate == 0.15)
            EXPECT_EQ(verdict, "");
        else
            EXPECT_TRUE(contains(verdict, "curvature rate")) << verdict;
    }
}

// Rows that jump: sideways by 5 cm, 1 cm ahead along the path (s unchanged), a 0.01 rad heading jump, a
// curvature step; each at one row in the middle.
TEST(TrajectoryJudge, TeleportsAndJumpsAreCaught)
{
    const Trajectory ok = drive(arc(0.1), 15.0, 3.0, 1.0);
    const Scenario sc = worldFor(ok);
    ASSERT_EQ(firstTrajectoryViolation(sc, ok), "");
    const std::size_t k = ok.size() / 2;
    const auto broken = [&](const std::function<void(TrajectorySample &)> &edit)
    {
        Trajectory t = ok;
        for (std::size_t i = k; i < t.size(); ++i)
            edit(t[i]);
        return firstTrajectoryViolation(sc, t,
                                        []
                                        {
                                            test::JudgeOptions o;
                                            o.checkGoal = false; // the shifted end is judged by the step, not the goal
                                            return o;
                                        }());
    };
    EXPECT_NE(broken([](TrajectorySample &r) { r.y += 0.05; }), "") << "sideways";
    EXPECT_TRUE(contains(broken([](TrajectorySample &r) { r.x += 0.01 * std::cos(r.theta); }), "position jump"));
    EXPECT_NE(broken([](TrajectorySample &r) { r.theta += 0.01; }), "") << "heading";
    EXPECT_TRUE(contains(broken([](TrajectorySample &r) { r.kappa += 0.02; }), "curvature rate"));
    EXPECT_TRUE(contains(broken([](TrajectorySample &r) { r.t += 0.2; }), "apart"));
    EXPECT_NE(broken([](TrajectorySample &r) { r.s += 0.01; }), "") << "s ahead of the pose";
    EXPECT_NE(broken([](TrajectorySample &r) { r.x = std::nan(""); }), "");
}

TEST(TrajectoryJudge, StartAndGoalAreChecked)
{
    const Trajectory t = drive(straight(), 20.0, 3.0, 1.0);
    Scenario sc = worldFor(t);
    sc.goal.pose.x += 0.99 * sc.goal.positionTolerance;
    EXPECT_EQ(firstTrajectoryViolation(sc, t), "");
    sc.goal.pose.x += 0.02 * sc.goal.positionTolerance;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, t), "goal")) << firstTrajectoryViolation(sc, t);
    sc = worldFor(t);
    sc.goal.pose.theta = 1.01 * sc.goal.headingTolerance;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, t), "heading tolerance"));
    sc = worldFor(t);
    sc.start.pose.y = 0.01;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, t), "start pose"));
    sc = worldFor(t);
    Trajectory rolling = t;
    rolling.back().v = 0.01;
    EXPECT_NE(firstTrajectoryViolation(sc, rolling), "");
}

TEST(TrajectoryJudge, ObstaclesCsvOfARunFolderBecomesTheirScripts)
{
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("lastmile_judge_" + std::to_string(::getpid()) + ".csv");
    Scenario sc;
    MovingObstacle walker;
    walker.id = "walker";
    walker.shape = ObstacleShape::disk(0.35);
    walker.trajectory = ScriptedTrajectory(std::vector<Waypoint>{{0.0, {0.0, 0.0, 0.0}}});
    sc.movingObstacles.push_back(walker);
    {
        std::FILE *f = std::fopen(file.c_str(), "w");
        std::fputs("t,id,x,y,theta\n0,walker,1,2,0\n0.1,walker,1.5,2,0\n", f);
        std::fclose(f);
    }
    const std::vector<MovingObstacle> read = test::movingObstaclesFromCsv(file.string(), sc);
    ASSERT_EQ(read.size(), 1u);
    EXPECT_EQ(read[0].shape.radius, 0.35);
    ASSERT_EQ(read[0].trajectory.waypoints().size(), 2u);
    EXPECT_EQ(read[0].trajectory.waypoints()[1].pose.x, 1.5);
    {
        std::FILE *f = std::fopen(file.c_str(), "w");
        std::fputs("t,id,x,y,theta\n0,truck,1,2,0\n", f);
        std::fclose(f);
    }
    EXPECT_THROW(test::movingObstaclesFromCsv(file.string(), sc), std::runtime_error);
    std::filesystem::remove(file);
}

// Reversing: 5 m forward, a 0.5 s stop, 5 m back to the start along the same line (theta stays the
// body heading, v < 0, s counts on). It passes for a car with max_reverse_speed 1.5; the same rows
// fail for a forward-only car (negative speed), above a 1 m/s reverse limit, and without the rows at
// rest between the directions (a direction change without stopping).
TEST(TrajectoryJudge, ReversingNeedsTheLimitAndAStopAtTheCusp)
{
    const Trajectory forward = drive(straight(), 5.0, 1.5, 1.0, 0.0);
    Trajectory rows = forward;
    const double tCusp = forward.back().t;
    for (double t = tCusp + 0.02; t < tCusp + 0.5 - 1e-9; t += 0.02)
    {
        TrajectorySample r = forward.back();
        r.t = t;
        rows.push_back(r);
    }
    const std::size_t firstBack = rows.size();
    for (std::size_t k = 1; k < forward.size(); ++k)
    {
        TrajectorySample r = forward[k];
        r.t += tCusp + 0.5;
        r.x = 5.0 - forward[k].s;
        r.s = 5.0 + forward[k].s;
        r.v = -forward[k].v;
        r.a = -forward[k].a;
        rows.push_back(r);
    }
    Scenario sc = worldFor(rows);
    sc.vehicle.maxReverseSpeed = 1.5;
    EXPECT_EQ(firstTrajectoryViolation(sc, rows), "");
    sc.vehicle.maxReverseSpeed = 0.0;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, rows), "negative speed"));
    sc.vehicle.maxReverseSpeed = 1.0;
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, rows), "below -max_reverse_speed"));
    sc.vehicle.maxReverseSpeed = 1.5;
    Trajectory noStop(rows.begin(), rows.begin() + static_cast<long>(forward.size()) - 1); // ends still moving
    noStop.insert(noStop.end(), rows.begin() + static_cast<long>(firstBack), rows.end());
    for (std::size_t k = forward.size() - 1; k < noStop.size(); ++k)
        noStop[k].t -= 0.5 + 0.02; // close the gap in time
    EXPECT_TRUE(contains(firstTrajectoryViolation(sc, noStop), "direction changes without stopping"));
}
