#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "Commands.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"

namespace fs = std::filesystem;

namespace
{
    fs::path tempDir()
    {
        fs::path d = fs::temp_directory_path() / ("lastmile_plan_cli_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }
    std::string scenario(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/" + name + ".json";
    }
} // namespace

// corridor_90, parking_lot and grid_map must be solved; disk_world is reported (see docs/planner.md).
TEST(PlanCli, ShippedScenariosWriteValidTrajectories)
{
    const fs::path dir = tempDir();
    for (const std::string name : {"corridor_90", "parking_lot", "grid_map"})
    {
        const fs::path out = dir / (name + ".csv"), svg = dir / (name + ".svg");
        const int rc =
            lastmile::cli::runPlan({scenario(name), "--out", out.string(), "--svg", svg.string(), "--time-limit", "3"});
        ASSERT_EQ(rc, 0) << name;
        const lastmile::Trajectory t = lastmile::readTrajectoryCsv(out.string());
        const lastmile::VehicleParams v = lastmile::loadScenario(scenario(name)).vehicle;
        ASSERT_GT(t.size(), 2u);
        EXPECT_EQ(t.front().t, 0.0);
        EXPECT_EQ(t.back().v, 0.0);
        for (const lastmile::TrajectorySample &r : t)
        {
            // Exactly within the limits, as a strict checker of the file reads them (no tolerance).
            ASSERT_LE(std::abs(r.kappa), v.maxCurvature) << name << " t " << r.t;
            ASSERT_LE(std::abs(r.a), v.maxAccel) << name << " t " << r.t;
            ASSERT_GE(r.v, 0.0) << name << " t " << r.t;
            ASSERT_LE(r.v, v.maxSpeed) << name << " t " << r.t;
        }
        for (std::size_t i = 1; i < t.size(); ++i)
        {
            ASSERT_GT(t[i].t, t[i - 1].t);
            ASSERT_LE(t[i].t - t[i - 1].t, 0.1 + 1e-9);
            ASSERT_LE(t[i].s - t[i - 1].s, 0.1 + 1e-9);
            ASSERT_GE(t[i].s, t[i - 1].s);
            // Rows lie on the path: the heading turns by the mean curvature times the distance (trapezoid
            // rule, exact to ~1e-6 at this spacing; rows interpolated between path samples were 3e-5 off).
            const double ds = t[i].s - t[i - 1].s;
            ASSERT_NEAR(lastmile::angleDifference(t[i].theta, t[i - 1].theta), 0.5 * (t[i].kappa + t[i - 1].kappa) * ds,
                        1e-5)
                << name << " t " << t[i].t;
            ASSERT_NEAR(std::hypot(t[i].x - t[i - 1].x, t[i].y - t[i - 1].y), ds, 1e-5) << name << " t " << t[i].t;
        }
        EXPECT_TRUE(fs::exists(svg));
    }
    fs::remove_all(dir);
}

// --shortcut: the same search, its path shortened; the file is still valid (exact rectangle vs the
// static obstacles at every row, limits) and the path is never longer.
TEST(PlanCli, ShortcutWritesAValidTrajectoryThatIsNeverLonger)
{
    const fs::path dir = tempDir();
    double rawSum = 0.0, shortSum = 0.0;
    for (const std::string name : {"corridor_90", "parking_lot", "grid_map", "disk_world"})
    {
        const fs::path raw = dir / (name + "_raw.csv"), cut = dir / (name + "_cut.csv");
        const std::vector<std::string> args = {scenario(name), "--time-limit", "3", "--seed", "2"};
        std::vector<std::string> rawArgs = args, cutArgs = args;
        rawArgs.insert(rawArgs.end(), {"--out", raw.string()});
        cutArgs.insert(cutArgs.end(), {"--out", cut.string(), "--shortcut"});
        const int rc = lastmile::cli::runPlan(rawArgs);
        ASSERT_EQ(lastmile::cli::runPlan(cutArgs), rc) << name;
        if (rc != 0)
            continue;
        const lastmile::Scenario sc = lastmile::loadScenario(scenario(name));
        const lastmile::Trajectory a = lastmile::readTrajectoryCsv(raw.string());
        const lastmile::Trajectory b = lastmile::readTrajectoryCsv(cut.string());
        EXPECT_LE(b.back().s, a.back().s + 1e-9) << name;
        rawSum += a.back().s;
        shortSum += b.back().s;
        for (const lastmile::TrajectorySample &r : b)
        {
            ASSERT_FALSE(lastmile::rectangleHitsStaticObstacle({r.x, r.y, r.theta}, sc)) << name << " s " << r.s;
            ASSERT_LE(std::abs(r.kappa), sc.vehicle.maxCurvature) << name;
            ASSERT_LE(std::abs(r.a), sc.vehicle.maxAccel) << name;
        }
    }
    EXPECT_LT(shortSum, rawSum);
    fs::remove_all(dir);
}

namespace
{
    /** Does the ego rectangle at \e ego hit moving obstacle \e o at time \e t (exact geometry)? */
    bool hitsMovingObstacle(const lastmile::Scenario &sc, const lastmile::Pose2 &ego, const lastmile::MovingObstacle &o,
                            double t)
    {
        using namespace lastmile;
        const RectangleCorners car = orientedRectangle(ego, sc.vehicle.length, sc.vehicle.width);
        const Pose2 p = o.trajectory.poseAt(t);
        if (o.shape.type == ObstacleShape::Type::Disk)
            return rectangleIntersectsDisk(car, Eigen::Vector2d(p.x, p.y), o.shape.radius);
        return rectanglesIntersect(car, orientedRectangle(p, o.shape.length, o.shape.width));
    }
} // namespace

// Open loop against the scripted obstacles: every written trajectory is checked independently, at its
// rows and every 10 ms between them (ego pose interpolated between rows <= 0.1 s and 0.1 m apart),
// against the exact obstacle rectangles and disks, the static obstacles and the motion limits. A
// scenario may end without a trajectory only with status "no_safe_timing" (exit 1).
TEST(PlanCli, DynamicScenariosAreTimedSafelyOrRefused)
{
    using namespace lastmile;
    const fs::path dir = tempDir();
    int written = 0;
    // Bypass with three seeds: seeds 1, 2 and 3 plan paths on the centre line, which the oncoming car
    // sweeps, and are timed only after the path is planned again around its swept region.
    const std::pair<std::string, int> runs[] = {{"cross", 1},  {"overtake", 1}, {"bypass", 1},
                                                {"bypass", 2}, {"bypass", 3},   {"follow", 1},
                                                {"wait", 1},   {"blocked", 1},  {"pedestrian", 1}};
    for (const auto &[name, seed] : runs)
    {
        const std::string file = scenario("dynamic/" + name);
        const Scenario sc = loadScenario(file);
        const fs::path out = dir / (name + std::to_string(seed) + ".csv");
        const int rc = cli::runPlan({file, "--out", out.string(), "--time-limit", "3", "--seed", std::to_string(seed)});
        ASSERT_TRUE(rc == 0 || rc == 1) << name;
        if (rc == 1)
        {
            EXPECT_FALSE(fs::exists(out)) << name;
            continue;
        }
        ++written;
        const Trajectory traj = readTrajectoryCsv(out.string());
        ASSERT_GT(traj.size(), 2u);
        const VehicleParams &v = sc.vehicle;
        for (std::size_t i = 0; i < traj.size(); ++i)
        {
            const TrajectorySample &r = traj[i];
            ASSERT_LE(r.v, v.maxSpeed + 1e-6) << name;
            ASSERT_GE(r.v, -1e-9) << name;
            ASSERT_LE(std::abs(r.a), v.maxAccel) << name;
            ASSERT_LE(std::abs(r.kappa), v.maxCurvature) << name;
            ASSERT_FALSE(rectangleHitsStaticObstacle(Pose2{r.x, r.y, r.theta}, sc)) << name << " t=" << r.t;
            if (i == 0)
                continue;
            const TrajectorySample &q = traj[i - 1];
            ASSERT_LE(r.t - q.t, 0.1 + 1e-9);
            ASSERT_LE(r.s - q.s, 0.1 + 1e-9);
            const int steps = static_cast<int>(std::ceil((r.t - q.t) / 0.01));
            for (int k = 0; k <= steps; ++k)
            {
                const double f = static_cast<double>(k) / steps;
                const Pose2 ego{q.x + f * (r.x - q.x), q.y + f * (r.y - q.y),
                                q.theta + f * angleDifference(r.theta, q.theta)};
                for (const MovingObstacle &o : sc.movingObstacles)
                    ASSERT_FALSE(hitsMovingObstacle(sc, ego, o, q.t + f * (r.t - q.t)))
                        << name << ": hits " << o.id << " at t = " << q.t + f * (r.t - q.t);
            }
        }
    }
    EXPECT_EQ(written, static_cast<int>(std::size(runs)));
    fs::remove_all(dir);
}

TEST(PlanCli, BadInputExitsTwoAndWritesNothing)
{
    const fs::path dir = tempDir();
    const fs::path bad = dir / "bad.json", out = dir / "out.csv";
    std::FILE *f = std::fopen(bad.c_str(), "w");
    std::fputs("{\"format\": \"lastmile.scenario/1\", \"bounds\": 3}", f);
    std::fclose(f);
    EXPECT_EQ(lastmile::cli::runPlan({bad.string(), "--out", out.string()}), 2);
    EXPECT_EQ(lastmile::cli::runPlan({(dir / "missing.json").string(), "--out", out.string()}), 2);
    EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90")}), 2); // no --out
    EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90"), "--out", out.string(), "--sampling", "x"}), 2);
    // Beyond a day (OMPL's deadline overflowed above ~9.2e9 s and timed out at once), and not numbers.
    for (const char *limit : {"1e10", "86401", "0", "nan", "inf"})
        EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90"), "--out", out.string(), "--time-limit", limit}), 2)
            << limit;
    for (const char *seed : {"-1", "4294967296", "x"})
        EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90"), "--out", out.string(), "--seed", seed}), 2) << seed;
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}

// A moving start: the trajectory starts at the start speed, or, when the path is shorter than the
// braking distance, there is none (exit 1, nothing written). Before, a 0.3 m path from 2 m/s was
// written starting at 0.77 m/s, the speed from which it could still stop.
TEST(PlanCli, MovingStartKeepsItsSpeedOrIsRefused)
{
    const fs::path dir = tempDir();
    auto write = [&](const std::string &name, double goalX, double v)
    {
        const fs::path file = dir / (name + ".json");
        std::FILE *f = std::fopen(file.c_str(), "w");
        std::fprintf(
            f,
            "{\"format\": \"lastmile.scenario/1\", \"name\": \"%s\", \"bounds\": {\"xmin\": -20, \"ymin\": -20, "
            "\"xmax\": 40, \"ymax\": 20}, \"vehicle\": {\"length\": 4.0, \"width\": 1.8, \"max_curvature\": 0.25, "
            "\"max_curvature_rate\": 0.15, \"max_speed\": 3.0, \"max_accel\": 1.0}, \"start\": {\"x\": 0, \"y\": 0, "
            "\"theta\": 0, \"v\": %.17g}, \"goal\": {\"x\": %.17g, \"y\": 0, \"theta\": 0}}",
            name.c_str(), v, goalX);
        std::fclose(f);
        return file.string();
    };
    const fs::path out = dir / "out.csv";
    // 20 m ahead at 3 m/s (braking takes 4.5 m).
    ASSERT_EQ(lastmile::cli::runPlan({write("far", 20.0, 3.0), "--out", out.string()}), 0);
    const lastmile::Trajectory t = lastmile::readTrajectoryCsv(out.string());
    ASSERT_GT(t.size(), 2u);
    EXPECT_EQ(t.front().v, 3.0);
    EXPECT_EQ(t.back().v, 0.0);
    fs::remove(out);
    // The goal is the start pose: the planner's shortest way into the goal region is far shorter than the 2 m
    // that braking from 2 m/s takes.
    EXPECT_EQ(lastmile::cli::runPlan({write("here", 0.0, 2.0), "--out", out.string()}), 1);
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}
