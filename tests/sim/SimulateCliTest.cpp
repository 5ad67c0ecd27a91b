// `lastmile simulate`: bad input, no first path, fast cars and several runs, judged from what it writes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/TestTempDir.h"
#include "Commands.h"
#include "TraceFormat.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"
#include "sim/Simulator.h"

using namespace lastmile;
using test::expectTraceFormat;

namespace
{
    std::string scenarioFile(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/" + name + ".json";
    }
} // namespace

TEST(SimulateCli, BadInputExitsTwoAndWritesNothing)
{
    const test::TempDir dir;
    const std::string bad = dir.write("bad.json", "{\"format\": \"lastmile.scenario/1\", \"radus\": 1}");
    const std::string out = dir.file("out");
    EXPECT_EQ(cli::runSimulate({bad, "--out", out}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian")}), cli::EXIT_BAD_INPUT); // no --out
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", out, "--runs", "0"}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(out));
}

namespace
{
    /** The pedestrian scenario with \e edit applied to its JSON, written to \e dir. */
    template <class Edit>
    std::string editedPedestrian(const test::TempDir &dir, const std::string &name, Edit edit)
    {
        nlohmann::json j = nlohmann::json::parse(readFile(scenarioFile("pedestrian")));
        edit(j);
        return dir.write(name, j.dump());
    }

    const nlohmann::json ROAD_WALL = {{"type", "polygon"}, {"vertices", {{4.5, -4}, {5.5, -4}, {5.5, 4}, {4.5, 4}}}};
} // namespace

// No first path (once reported "stopped" at t = 0 with v = 0 and exit 0, even for a car at
// 3 m/s 2.5 m before a wall): exit 1; a moving car brakes at max_accel along its start curvature and
// is judged like any run (here it cannot stop before the wall: 4.5 m needed); a car at rest stays.
TEST(SimulateCli, NoFirstPathIsExitOneAndAMovingCarBrakes)
{
    const test::TempDir dir;
    const std::string walled = editedPedestrian(dir, "walled.json",
                                                [](nlohmann::json &j)
                                                {
                                                    j["start"]["v"] = 3.0;
                                                    j["static_obstacles"].push_back(ROAD_WALL);
                                                });
    const std::string out = dir.file("walled");
    EXPECT_EQ(cli::runSimulate({walled, "--out", out}), cli::EXIT_NOT_DONE);
    const nlohmann::json m = nlohmann::json::parse(readFile(out + "/metrics.json"));
    EXPECT_FALSE(m["planned"].get<bool>());
    EXPECT_TRUE(m["collided"].get<bool>());
    const Trajectory trace = readTrajectoryCsv(out + "/trace.csv");
    ASSERT_GT(trace.size(), 10u);
    for (const TrajectorySample &r : trace)
    {
        EXPECT_NEAR(r.v, 3.0 - r.t, 1e-9); // braking at 1 m/s^2 from 3 m/s
        EXPECT_NEAR(r.x, 3.0 * r.t - 0.5 * r.t * r.t, 1e-9);
        EXPECT_EQ(r.y, -2.0);
        EXPECT_EQ(r.a, -1.0);
    }
    // The front bumper (x + 2) reaches the wall at x = 4.5 when 3 t - t^2 / 2 = 2.5.
    const double hit = 3.0 - std::sqrt(9.0 - 5.0);
    EXPECT_NEAR(m["collision_time"].get<double>(), hit, 0.011);
    EXPECT_TRUE(m["collided_while_moving"].get<bool>()); // it was braking at 3 - hit m/s
    EXPECT_FALSE(m["frozen"].get<bool>());
    EXPECT_TRUE(m["time_to_goal_ratio"].is_null());

    const std::string goalInWall = editedPedestrian(dir, "goal.json",
                                                    [](nlohmann::json &j)
                                                    {
                                                        j["goal"]["x"] = 5.0;
                                                        j["static_obstacles"].push_back(ROAD_WALL);
                                                    });
    const std::string out2 = dir.file("goal");
    EXPECT_EQ(cli::runSimulate({goalInWall, "--out", out2}), cli::EXIT_NOT_DONE);
    const Trajectory standing = readTrajectoryCsv(out2 + "/trace.csv");
    ASSERT_EQ(standing.size(), 1u);
    EXPECT_EQ(standing.front().v, 0.0);
}

namespace
{
    /** A car at \e speed (1 m/s forward or -1 m/s backing) until t = 2, then standing; s the distance driven. */
    Trajectory driveThenStand(double speed)
    {
        Trajectory trace;
        for (int k = 0; k <= 50; ++k)
        {
            TrajectorySample r;
            r.t = 0.1 * k;
            r.s = std::min(r.t, 2.0);
            r.v = r.t < 2.0 ? speed : 0.0;
            trace.push_back(r);
        }
        return trace;
    }
} // namespace

// A collision counts as "while moving" when the car drove within the second before it. Closed
// forms: a car at 1 m/s until t = 2, then standing: at t = 2.5 it moved (0.5 m in [1.5, 2.5]), at
// t = 2.99 by 1 cm (in [1.99, 2]), at t = 3 (window [2, 3], ends interpolated) and 3.5 not.
TEST(FaultAccounting, MovedWithinTheLastSecondFromTheArcLength)
{
    const Trajectory trace = driveThenStand(1.0);
    EXPECT_TRUE(sim::movedWithin(trace, 2.5, sim::MOVING_WINDOW_S));
    EXPECT_TRUE(sim::movedWithin(trace, 2.99, sim::MOVING_WINDOW_S)); // 1 cm in [1.99, 2]
    EXPECT_FALSE(sim::movedWithin(trace, 3.0, sim::MOVING_WINDOW_S));
    EXPECT_FALSE(sim::movedWithin(trace, 3.5, sim::MOVING_WINDOW_S));
    EXPECT_TRUE(sim::movedWithin(trace, 0.5, sim::MOVING_WINDOW_S)); // the window begins before the trace
    EXPECT_FALSE(sim::movedWithin({}, 1.0, sim::MOVING_WINDOW_S));
}

// Reversing counts as moving: the same closed forms with the car backing at 1 m/s (v = -1, s the
// distance driven, non-decreasing), the same verdicts as driving forward.
TEST(FaultAccounting, ReversingIsMoving)
{
    const Trajectory back = driveThenStand(-1.0), ahead = driveThenStand(1.0);
    for (const double t : {0.5, 2.5, 2.99, 3.0, 3.5})
    {
        EXPECT_EQ(sim::movedWithin(back, t, sim::MOVING_WINDOW_S), t < 3.0) << "t = " << t;
        EXPECT_EQ(sim::movedWithin(back, t, sim::MOVING_WINDOW_S), sim::movedWithin(ahead, t, sim::MOVING_WINDOW_S));
    }
}

// A car that may reverse is simulated (the loop drives either way): Pedestrian with max_reverse_speed
// 1 m/s runs, reaches its goal and writes its run folder.
TEST(SimulateCli, ReversingCarsAreSimulated)
{
    const test::TempDir dir;
    const std::string reversing =
        editedPedestrian(dir, "reversing.json", [](nlohmann::json &j) { j["vehicle"]["max_reverse_speed"] = 1.0; });
    EXPECT_EQ(cli::runSimulate({reversing, "--out", dir.file("reversing")}), cli::EXIT_DONE);
    const nlohmann::json metrics = nlohmann::json::parse(readFile(dir.file("reversing/metrics.json")));
    EXPECT_TRUE(metrics["reached_goal"].get<bool>());
    EXPECT_FALSE(metrics["collided"].get<bool>());
}

// Bad input that once ran or wrote: a sensing rate the simulator
// cannot scan at (1e300 Hz ran for ever), robustness options named by their flags, an output path
// that would leave a half-written run folder.
TEST(SimulateCli, UnusableRatesAndOutputPathsAreBadInputAndWriteNothing)
{
    const test::TempDir dir;
    const std::string fast =
        editedPedestrian(dir, "fast.json", [](nlohmann::json &j) { j["sensing"]["rate_hz"] = 1e300; });
    EXPECT_EQ(cli::runSimulate({fast, "--out", dir.file("fast")}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(dir.file("fast")));
    // A time limit the simulator cannot keep in memory (1e300 s once overflowed the step count
    // and crashed) and a speed its step cannot follow.
    const std::string endless =
        editedPedestrian(dir, "endless.json", [](nlohmann::json &j) { j["time_limit"] = 1e300; });
    EXPECT_EQ(cli::runSimulate({endless, "--out", dir.file("endless")}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(dir.file("endless")));
    const std::string rocket =
        editedPedestrian(dir, "rocket.json", [](nlohmann::json &j) { j["vehicle"]["max_speed"] = 1000.0; });
    EXPECT_EQ(cli::runSimulate({rocket, "--out", dir.file("rocket")}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(dir.file("rocket")));
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", dir.file("n"), "--noise-scale", "inf"}),
              cli::EXIT_BAD_INPUT);
    EXPECT_EQ(cli::runSimulate({dir.path(), "--out", dir.file("d")}), cli::EXIT_BAD_INPUT); // a directory

    const std::string one = dir.file("one");
    std::filesystem::create_directories(one + "/metrics.json");
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", one}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(one + "/trace.csv"));

    const std::string several = dir.file("several");
    std::filesystem::create_directories(several);
    dir.write("several/run_001", "");
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", several, "--runs", "3"}), cli::EXIT_BAD_INPUT);
    EXPECT_FALSE(std::filesystem::exists(several + "/run_000"));
}

// A car faster than 10 m/s: the simulation step shrinks so that trace rows stay at most 0.1 m apart
// (at 30 m/s 10 ms rows would be 0.3 m apart); at the paper's speeds it stays 10 ms.
TEST(SimulateCli, FastCarsGetRowsAtMostATenthOfAMetreApart)
{
    const test::TempDir dir;
    const std::string fast = editedPedestrian(dir, "fast.json",
                                              [](nlohmann::json &j)
                                              {
                                                  j["vehicle"]["max_speed"] = 20.0;
                                                  j["start"]["v"] = 15.0;
                                                  j["time_limit"] = 5.0;
                                              });
    const int rc = cli::runSimulate({fast, "--out", dir.file("fast")});
    EXPECT_TRUE(rc == cli::EXIT_DONE || rc == cli::EXIT_NOT_DONE) << rc;
    const Trajectory trace = readTrajectoryCsv(dir.file("fast") + "/trace.csv");
    ASSERT_GT(trace.size(), 10u);
    EXPECT_GT(trace[1].s - trace[0].s, 0.05); // driving at > 10 m/s
    expectTraceFormat(trace, loadScenario(fast).vehicle);

    sim::SimulationConfig config;
    EXPECT_EQ(sim::simulationStepFor(config, 3.0), config.simulationStep);
    EXPECT_EQ(sim::simulationStepFor(config, 9.0), config.simulationStep);
    EXPECT_DOUBLE_EQ(sim::simulationStepFor(config, 20.0), 0.1 / 23.0);
}

TEST(SimulateCli, SeveralRunsWriteOneFolderEach)
{
    const test::TempDir dir;
    const std::string out = dir.file("runs");
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", out, "--seed", "3", "--runs", "2"}),
              cli::EXIT_DONE);
    for (const char *run : {"run_000", "run_001"})
        for (const char *f : {"trace.csv", "obstacles.csv", "metrics.json", "run.svg"})
            EXPECT_TRUE(std::filesystem::exists(out + "/" + run + "/" + f)) << run << "/" << f;
    const nlohmann::json m = nlohmann::json::parse(readFile(out + "/run_001/metrics.json"));
    EXPECT_EQ(m["seed"].get<int>(), 4);
    // runs.csv: simulate does not time its runs, so wall_s and cpu_s are empty (they were written as 0).
    // The standing sums after them are written.
    const auto fields = [](const std::string &line)
    {
        std::vector<std::string> out(1);
        for (const char c : line)
            if (c == ',')
                out.emplace_back();
            else
                out.back().push_back(c);
        return out;
    };
    std::istringstream runs(readFile(out + "/runs.csv"));
    std::string header, row;
    std::getline(runs, header);
    const std::vector<std::string> names = fields(header);
    const auto column = [&names](const char *name)
    { return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()); };
    ASSERT_LT(column("cpu_s"), names.size());
    ASSERT_EQ(column("cpu_s"), column("wall_s") + 1);
    ASSERT_LT(column("standing_budget_s"), names.size());
    int rows = 0;
    while (std::getline(runs, row))
    {
        const std::vector<std::string> f = fields(row);
        ASSERT_EQ(f.size(), names.size()) << row;
        EXPECT_EQ(f[column("wall_s")], "") << row;
        EXPECT_EQ(f[column("cpu_s")], "") << row;
        EXPECT_GE(std::stod(f[column("standing_s")]), 1.0) << row; // the warm-up at the start alone
        ++rows;
    }
    EXPECT_EQ(rows, 2);
}

TEST(SimulationConfig, DefaultsAreValidAndBadValuesAreNamed)
{
    EXPECT_EQ(sim::SimulationConfig().validate(), "");
    sim::SimulationConfig c;
    c.simulationStep = 0.03;
    EXPECT_NE(c.validate().find("simulationStep"), std::string::npos);
    c = sim::SimulationConfig();
    c.cycle = std::nan("");
    EXPECT_NE(c.validate().find("cycle"), std::string::npos);
    c = sim::SimulationConfig();
    c.missProbability = 1.0;
    EXPECT_NE(c.validate().find("missProbability"), std::string::npos);
}

TEST(SimulationConfig, TheTrackerIsToldTheSensorsNoise)
{
    Scenario sc;
    sc.sensing.positionNoiseStd = 0.2;
    sim::SimulationConfig c;
    c.noiseScale = 3.0;
    EXPECT_DOUBLE_EQ(c.loopConfig(sc).tracker.measurementStd, 0.6);
    sc.sensing.positionNoiseStd = 0.0; // a noise-free sensor: the filter still needs R > 0
    EXPECT_DOUBLE_EQ(c.loopConfig(sc).tracker.measurementStd, 1e-3);
    EXPECT_EQ(c.loopConfig(sc).tracker.standingSpeed, replanning::ReplanningConfig().tracker.standingSpeed);
}
