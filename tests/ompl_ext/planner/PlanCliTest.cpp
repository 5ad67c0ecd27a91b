#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Commands.h"
#include "TrajectoryJudge.h"
#include "lastmile/core/DiskWorld.h"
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

    /**
     * Every run below with it solves in well under 0.1 s; the time limit is only a guard against a hang,
     * and with --first-solution a run's result depends on its seed alone (the search stops at its first
     * solution).
     */
    const char *const HANG_GUARD_S = "60";

    /**
     * The independent judge on a written file: collision-free (exact rectangle, proven between rows),
     * within the limits, continuous, from the start to rest in the goal region. Controls: the same rows
     * with a 5 cm disk 1 cm into the car's front-left corner at the middle row are caught, as a static
     * disk and as a moving one that is there only at that row's time.
     */
    void expectJudgedValid(const lastmile::Scenario &sc, const fs::path &csv, const std::string &label)
    {
        using namespace lastmile;
        const Trajectory t = readTrajectoryCsv(csv.string());
        ASSERT_GT(t.size(), 2u) << label;
        EXPECT_EQ(test::firstTrajectoryViolation(sc, t), "") << label;
        const TrajectorySample &m = t[t.size() / 2];
        EXPECT_NE(test::firstTrajectoryViolation(test::withCornerProbe(sc, m, false), t).find("static obstacle"),
                  std::string::npos)
            << label << ": the static control was not caught";
        EXPECT_NE(test::firstTrajectoryViolation(test::withCornerProbe(sc, m, true), t).find("moving obstacle 'probe'"),
                  std::string::npos)
            << label << ": the moving control was not caught";
    }
} // namespace

// The shipped static scenarios (seeds 1 and 2) and the random disk worlds 1..10 (no scenario file) are
// all solved, and every written trajectory passes the judge.
TEST(PlanCli, ShippedScenariosAndDiskWorldsWriteJudgedTrajectories)
{
    const fs::path dir = tempDir();
    for (const std::string name : {"corridor_90", "parking_lot", "grid_map", "disk_world"})
        for (const char *seed : {"1", "2"})
        {
            const std::string label = name + " seed " + seed;
            const fs::path out = dir / (name + seed + ".csv"), svg = dir / (name + seed + ".svg");
            const int rc = lastmile::cli::runPlan({scenario(name), "--out", out.string(), "--svg", svg.string(),
                                                   "--seed", seed, "--time-limit", HANG_GUARD_S, "--first-solution"});
            ASSERT_EQ(rc, 0) << label;
            expectJudgedValid(lastmile::loadScenario(scenario(name)), out, label);
            EXPECT_TRUE(fs::exists(svg)) << label;
        }
    for (unsigned world = 1; world <= 10; ++world)
    {
        const fs::path out = dir / ("disks" + std::to_string(world) + ".csv");
        ASSERT_EQ(lastmile::cli::runPlan({"--out", out.string(), "--seed", std::to_string(world), "--time-limit",
                                          HANG_GUARD_S, "--first-solution"}),
                  0)
            << "disk world " << world;
        expectJudgedValid(lastmile::makeDiskWorld(world), out, "disk world " + std::to_string(world));
    }
    fs::remove_all(dir);
}

// The shipped reversing scenarios (a three-point turn in a dead end, reversing into a bay, parallel
// parking): each is solved (first solution, seeds 1 and 2), the written trajectory passes the judge
// with the car's reverse limit, and it drives backwards (a row with v < 0, all within the limit). The
// control: the dead end with max_reverse_speed 0 has no forward path (a U-turn needs 2 / kmax + the
// width = 9.8 m, the street is 8 m), so planning it times out (exit 1).
TEST(PlanCli, ReversingScenariosWriteJudgedTrajectoriesThatReverse)
{
    const fs::path dir = tempDir();
    for (const std::string name : {"three_point_turn", "reverse_bay_parking", "parallel_parking"})
        for (const char *seed : {"1", "2"})
        {
            const std::string label = name + " seed " + seed;
            const fs::path out = dir / (name + seed + ".csv");
            ASSERT_EQ(lastmile::cli::runPlan({scenario(name), "--out", out.string(), "--seed", seed, "--time-limit",
                                              HANG_GUARD_S, "--first-solution"}),
                      0)
                << label;
            const lastmile::Scenario sc = lastmile::loadScenario(scenario(name));
            expectJudgedValid(sc, out, label);
            double mostBackwards = 0.0;
            for (const lastmile::TrajectorySample &r : lastmile::readTrajectoryCsv(out.string()))
                mostBackwards = std::min(mostBackwards, r.v);
            EXPECT_LT(mostBackwards, 0.0) << label;
            EXPECT_GE(mostBackwards, -sc.vehicle.maxReverseSpeed * (1.0 + 1e-9)) << label;
        }
    std::string text;
    {
        std::FILE *f = std::fopen(scenario("three_point_turn").c_str(), "r");
        ASSERT_NE(f, nullptr);
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
            text.append(buf, n);
        std::fclose(f);
    }
    const std::string key = "\"max_reverse_speed\": 1.5";
    ASSERT_NE(text.find(key), std::string::npos);
    text.replace(text.find(key), key.size(), "\"max_reverse_speed\": 0");
    const fs::path forwardOnly = dir / "forward_only.json", out = dir / "forward_only.csv";
    {
        std::FILE *f = std::fopen(forwardOnly.string().c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    EXPECT_EQ(lastmile::cli::runPlan({forwardOnly.string(), "--out", out.string(), "--time-limit", "1"}),
              lastmile::cli::EXIT_NOT_DONE);
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}

// The default (the first path improved for 55 % of --time-limit, then shortened) against
// --first-solution (the paper's first path): every shipped scenario is solved both ways, both files pass
// the judge, the default is never longer (the first path is its first candidate and the shortcut never
// lengthens), and it is shorter in total.
TEST(PlanCli, DefaultQualityWritesAJudgedTrajectoryNeverLongerThanTheFirstSolution)
{
    const fs::path dir = tempDir();
    double firstSum = 0.0, defaultSum = 0.0;
    for (const std::string name : {"corridor_90", "parking_lot", "grid_map", "disk_world"})
    {
        const fs::path first = dir / (name + "_first.csv"), improved = dir / (name + "_default.csv");
        const std::vector<std::string> args = {scenario(name), "--time-limit", "2", "--seed", "2"};
        std::vector<std::string> firstArgs = args, defaultArgs = args;
        firstArgs.insert(firstArgs.end(), {"--out", first.string(), "--first-solution"});
        defaultArgs.insert(defaultArgs.end(), {"--out", improved.string()});
        ASSERT_EQ(lastmile::cli::runPlan(firstArgs), 0) << name;
        ASSERT_EQ(lastmile::cli::runPlan(defaultArgs), 0) << name;
        const lastmile::Scenario sc = lastmile::loadScenario(scenario(name));
        const lastmile::Trajectory a = lastmile::readTrajectoryCsv(first.string());
        const lastmile::Trajectory b = lastmile::readTrajectoryCsv(improved.string());
        EXPECT_LE(b.back().s, a.back().s + 1e-9) << name;
        firstSum += a.back().s;
        defaultSum += b.back().s;
        expectJudgedValid(sc, first, name + " --first-solution");
        expectJudgedValid(sc, improved, name);
    }
    EXPECT_LT(defaultSum, firstSum);
    fs::remove_all(dir);
}

// plan.svg draws the planner's first path (class first-solution) under the final one; --first-solution
// gives a trajectory that ends where the first path ends (the same length).
TEST(PlanCli, SvgShowsTheFirstPathUnderTheFinalOne)
{
    const fs::path dir = tempDir();
    const fs::path out = dir / "svg.csv", svg = dir / "svg.svg", firstOut = dir / "svg_first.csv";
    ASSERT_EQ(
        lastmile::cli::runPlan({"--out", out.string(), "--svg", svg.string(), "--seed", "3", "--time-limit", "0.4"}),
        0);
    ASSERT_EQ(
        lastmile::cli::runPlan({"--out", firstOut.string(), "--seed", "3", "--time-limit", "0.4", "--first-solution"}),
        0);
    std::FILE *f = std::fopen(svg.string().c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
        text.append(buf, n);
    std::fclose(f);
    const std::size_t firstAt = text.find("class='first-solution'");
    const std::size_t finalAt = text.find("stroke='#000' stroke-width='2.5'");
    ASSERT_NE(firstAt, std::string::npos);
    ASSERT_NE(finalAt, std::string::npos);
    EXPECT_LT(firstAt, finalAt); // drawn first: under the final path
    // The improved path of disk world 3 is shorter than its first path (so the faded one is visible).
    EXPECT_LT(lastmile::readTrajectoryCsv(out.string()).back().s,
              lastmile::readTrajectoryCsv(firstOut.string()).back().s - 1.0);
    fs::remove_all(dir);
}

// Bad path-quality options: exit status 2 (docs/cli.md), one line naming the option and the value.
TEST(PlanCli, BadObjectiveAndConflictingOptionsAreBadInput)
{
    const fs::path dir = tempDir();
    const std::string out = (dir / "bad.csv").string();
    testing::internal::CaptureStderr();
    EXPECT_EQ(lastmile::cli::runPlan({"--out", out, "--objective", "fastest"}), 2);
    const std::string unknown = testing::internal::GetCapturedStderr();
    EXPECT_NE(unknown.find("--objective"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("'fastest'"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("length, smooth"), std::string::npos) << unknown;
    testing::internal::CaptureStderr();
    EXPECT_EQ(lastmile::cli::runPlan({"--out", out, "--improve", "1", "--first-solution"}), 2);
    const std::string both = testing::internal::GetCapturedStderr();
    EXPECT_NE(both.find("--improve and --first-solution"), std::string::npos) << both;
    EXPECT_FALSE(fs::exists(out));
    const fs::path runDir = dir / "run";
    testing::internal::CaptureStderr();
    EXPECT_EQ(lastmile::cli::runSimulate({"--out", runDir.string(), "--objective", "fastest"}), 2);
    const std::string simulated = testing::internal::GetCapturedStderr();
    EXPECT_NE(simulated.find("lastmile simulate: --objective must be one of length, smooth, got 'fastest'"),
              std::string::npos)
        << simulated;
    EXPECT_FALSE(fs::exists(runDir));
    // Control: a known objective is accepted.
    EXPECT_EQ(lastmile::cli::runPlan({"--out", out, "--objective", "smooth", "--time-limit", "0.2"}), 0);
    fs::remove_all(dir);
}

// Open loop against the scripted obstacles: every dynamic scenario is timed safely with seeds 1, 2 and
// 3, and the judge proves each written trajectory clear of the moving obstacles' exact boxes and disks
// (and the static obstacles, the limits, the goal). Bypass: seeds 1, 2 and 3 first plan paths on the
// centre line, which the oncoming car sweeps; they are timed only after the path is planned again
// around its swept region.
TEST(PlanCli, DynamicScenariosAreTimedSafely)
{
    using namespace lastmile;
    const fs::path dir = tempDir();
    for (const std::string name : {"cross", "overtake", "bypass", "follow", "wait", "blocked", "pedestrian"})
        for (const char *seed : {"1", "2", "3"})
        {
            const std::string file = scenario("dynamic/" + name), label = name + " seed " + seed;
            const fs::path out = dir / (name + seed + ".csv");
            ASSERT_EQ(cli::runPlan({file, "--out", out.string(), "--time-limit", HANG_GUARD_S, "--first-solution",
                                    "--seed", seed}),
                      0)
                << label;
            const Scenario sc = loadScenario(file);
            expectJudgedValid(sc, out, label);
        }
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
    const std::string far = write("far", 20.0, 3.0);
    ASSERT_EQ(lastmile::cli::runPlan({far, "--out", out.string(), "--time-limit", HANG_GUARD_S, "--first-solution"}),
              0);
    const lastmile::Trajectory t = lastmile::readTrajectoryCsv(out.string());
    ASSERT_GT(t.size(), 2u);
    expectJudgedValid(lastmile::loadScenario(far), out, "far");
    EXPECT_EQ(t.front().v, 3.0);
    EXPECT_EQ(t.back().v, 0.0);
    fs::remove(out);
    // The goal is the start pose: the planner's shortest way into the goal region is far shorter than the 2 m
    // that braking from 2 m/s takes.
    EXPECT_EQ(lastmile::cli::runPlan(
                  {write("here", 0.0, 2.0), "--out", out.string(), "--time-limit", HANG_GUARD_S, "--first-solution"}),
              1);
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}
