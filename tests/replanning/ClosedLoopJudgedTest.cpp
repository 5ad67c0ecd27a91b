// Every shipped dynamic scenario driven in the simulated closed loop for several seeds, and the
// robustness conditions (missed detections, more noise, occlusion) on a few of them, each driven
// trace judged by the independent TrajectoryJudge (tests/support) against the scenario's true
// scripted obstacles: the exact footprint proven collision-free between rows, speed, acceleration,
// curvature and curvature rate within the vehicle's limits, pose continuity where replans are
// stitched in, the start, and the goal where the run must reach it. The simulator's own collision
// flag and distances are not used for the verdict.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TrajectoryJudge.h"
#include "lastmile/core/ScenarioIO.h"
#include "sim/Simulator.h"

using namespace lastmile;

namespace
{
    /** One closed-loop run: scenario, condition, seed, and whether it must end standing at the goal. */
    struct JudgedRun
    {
        std::string scenario;
        std::string condition; ///< nominal, miss20, noise3x, occlusion (as bench_closed_loop names them)
        std::uint64_t seed;
        bool mustReachGoal;
    };

    sim::SimulationConfig conditionConfig(const std::string &condition)
    {
        sim::SimulationConfig config;
        if (condition == "miss20")
            config.missProbability = 0.2;
        else if (condition == "noise3x")
            config.noiseScale = 3.0;
        else if (condition == "occlusion")
            config.occlusion = true;
        return config;
    }

    std::string runName(const ::testing::TestParamInfo<JudgedRun> &info)
    {
        return info.param.scenario + "_" + info.param.condition + "_seed" + std::to_string(info.param.seed);
    }

    std::ostream &operator<<(std::ostream &out, const JudgedRun &run)
    {
        return out << run.scenario << " " << run.condition << " seed " << run.seed;
    }

    class ClosedLoopJudged : public ::testing::TestWithParam<JudgedRun>
    {
    };

    /**
     * Every shipped dynamic scenario, seeds 1-3 (Wait 2 and 3: its runs cost ten times the others' CPU,
     * and ClosedLoopTest judges its seed 1): all reach the goal, Blocked too (it waits, then passes once
     * the stopped car has left; docs/closed-loop.md).
     */
    std::vector<JudgedRun> nominalRuns()
    {
        std::vector<JudgedRun> runs;
        for (const char *name : {"cross", "overtake", "bypass", "follow", "wait", "blocked", "pedestrian"})
            for (std::uint64_t seed = std::string(name) == "wait" ? 2 : 1; seed <= 3; ++seed)
                runs.push_back({name, "nominal", seed, true});
        // A car that reverses: it backs out of the passage, so the judge also sees cusps at rest,
        // no direction change without a stop and the reverse speed limit.
        for (std::uint64_t seed = 1; seed <= 3; ++seed)
            runs.push_back({"back_out", "nominal", seed, true});
        return runs;
    }

    /** Each robustness condition on three scenarios, seeds 1-3; all of these reach the goal. */
    std::vector<JudgedRun> robustnessRuns()
    {
        std::vector<JudgedRun> runs;
        const std::vector<std::pair<const char *, std::vector<const char *>>> plan{
            {"miss20", {"cross", "bypass", "pedestrian"}},
            {"noise3x", {"cross", "follow", "pedestrian"}},
            {"occlusion", {"bypass", "blocked", "pedestrian"}}};
        for (const auto &[condition, scenarios] : plan)
            for (const char *name : scenarios)
                for (std::uint64_t seed = 1; seed <= 3; ++seed)
                    runs.push_back({name, condition, seed, true});
        return runs;
    }
} // namespace

TEST_P(ClosedLoopJudged, DrivenTraceIsCollisionFreeWithinLimitsAndReachesTheGoal)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const JudgedRun &run = GetParam();
    const Scenario scenario =
        loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/" + run.scenario + ".json");
    const sim::SimulationResult result = sim::simulate(scenario, conditionConfig(run.condition), run.seed);
    ASSERT_TRUE(result.planned) << run << ": " << result.initialFailure;
    ASSERT_GE(result.trace.size(), 2u) << run;

    test::JudgeOptions options;
    options.checkGoal = run.mustReachGoal;
    const std::string violation = test::firstTrajectoryViolation(scenario, result.trace, options);
    EXPECT_EQ(violation, "") << run << " (replans " << result.replans << ", ends at t = " << result.trace.back().t
                             << " s)";
    if (run.mustReachGoal)
    {
        EXPECT_TRUE(result.reachedGoal) << run;
    }
    EXPECT_GT(test::minimumRowClearance(scenario, result.trace), 0.0) << run;
}

INSTANTIATE_TEST_SUITE_P(Nominal, ClosedLoopJudged, ::testing::ValuesIn(nominalRuns()), runName);
INSTANTIATE_TEST_SUITE_P(Robustness, ClosedLoopJudged, ::testing::ValuesIn(robustnessRuns()), runName);

// The judge sees a collision on a driven trace: the Pedestrian run's trace with a probe disk 1 cm into
// the car's front-left corner at a row halfway through, static and moving.
TEST(ClosedLoopJudgedControl, JudgeFindsAProbeOnADrivenTrace)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const Scenario scenario = loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/pedestrian.json");
    const sim::SimulationResult result = sim::simulate(scenario, sim::SimulationConfig(), 1);
    ASSERT_GE(result.trace.size(), 10u);
    const TrajectorySample &row = result.trace[result.trace.size() / 2];
    ASSERT_EQ(test::firstTrajectoryViolation(scenario, result.trace), "");
    for (bool moving : {false, true})
        EXPECT_NE(test::firstTrajectoryViolation(test::withCornerProbe(scenario, row, moving), result.trace), "")
            << (moving ? "moving" : "static") << " probe";
    // A stitched jump: one row moved sideways by 1 cm breaks continuity.
    Trajectory jumped = result.trace;
    jumped[jumped.size() / 2].y += 0.01;
    EXPECT_NE(test::firstTrajectoryViolation(scenario, jumped), "");
}
