// Replay of a simulated closed loop: with the counted work budget a run is the same bit for bit
// however slow the planner's host is; with the clock budget a slower host gives a different run.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/core/CpuTime.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/replanning/PathPlanner.h"
#include "sim/Simulator.h"

using namespace lastmile;

namespace
{
    /** The Blocked scenario, seed 3: some of its searches run to their budgets, and with a quarter of
        the work per budget its trace is a different one. */
    constexpr const char *SCENARIO = "blocked";
    constexpr std::uint64_t SEED = 3;
    /** The trace hash of that run, computed in a Release build; every build and host must give it. */
    constexpr std::uint64_t GOLDEN_TRACE_HASH = 0x2ee3ddf38908b7f8ULL;
    /** CPU time burnt at every check of the termination condition, s: about twice a CurveBiRRT
        iteration, so the slowed planner takes about three times as long. */
    constexpr double BURN_PER_CHECK = 100e-6;
    /** The slow-down of the clock-budget comparison, s per check: several times a check's own cost even
        in a sanitizer build (60-130 us there), so that the slowed planner's rate is well below 0.7 of
        the full-speed one whatever the host's speed. */
    constexpr double CLOCK_BUDGET_BURN_PER_CHECK = 300e-6;

    /** One search of a run: its budget, how it ended and how many checks its condition made. */
    struct Search
    {
        double timeLimit{0.0};
        ScenarioPlanStatus status{ScenarioPlanStatus::NoPath};
        unsigned long checks{0};
    };

    /** The searches of one run, in call order (the loop never calls its planner twice at once). */
    struct SearchLog
    {
        std::mutex mutex;
        std::vector<Search> searches;
    };

    /** \e inner with every check counted and, when \e burn > 0, made \e burn s of CPU time slower. */
    replanning::PathPlanner observedPlanner(replanning::PlanningBudget inner, double burn,
                                            const std::shared_ptr<SearchLog> &log)
    {
        auto checks = std::make_shared<unsigned long>(0);
        replanning::PlanningBudget budget = [inner, burn, checks](const replanning::PathRequest &request)
        {
            const ompl::base::PlannerTerminationCondition stop = inner(request);
            return ompl::base::PlannerTerminationCondition(
                [stop, burn, checks]
                {
                    ++*checks;
                    for (const double until = threadCpuSeconds() + burn; burn > 0.0 && threadCpuSeconds() < until;)
                    {
                    }
                    return stop();
                });
        };
        const replanning::PathPlanner planner = replanning::curveBiRRTPlanner(std::move(budget));
        return [planner, checks, log](const replanning::PathRequest &request)
        {
            *checks = 0;
            replanning::PlannedPath path = planner(request);
            const std::lock_guard<std::mutex> lock(log->mutex);
            log->searches.push_back({request.timeLimit, path.status, *checks});
            return path;
        };
    }

    struct SimulatedRun
    {
        sim::SimulationResult result;
        std::shared_ptr<SearchLog> log = std::make_shared<SearchLog>();
    };

    SimulatedRun simulate(replanning::PlanningBudget budget, double burn)
    {
        SimulatedRun run;
        sim::SimulationConfig config;
        config.planner = observedPlanner(std::move(budget), burn, run.log);
        const Scenario scenario =
            loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/" + SCENARIO + ".json");
        run.result = sim::simulate(scenario, config, SEED);
        return run;
    }

    /** FNV-1a over the bytes of every trace row's values. */
    std::uint64_t traceHash(const Trajectory &trace)
    {
        std::uint64_t h = 1469598103934665603ULL;
        const auto add = [&h](double v)
        {
            unsigned char bytes[sizeof v];
            std::memcpy(bytes, &v, sizeof v);
            for (unsigned char b : bytes)
                h = (h ^ b) * 1099511628211ULL;
        };
        for (const TrajectorySample &r : trace)
            for (double v : {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a})
                add(v);
        return h;
    }

    /** The searches that ran to their budgets, in call order. */
    std::vector<Search> searchesAtBudget(const SearchLog &log)
    {
        std::vector<Search> out;
        for (const Search &s : log.searches)
            if (s.status == ScenarioPlanStatus::Timeout)
                out.push_back(s);
        return out;
    }

    /** The work-budget run at full speed, shared by the tests. */
    const SimulatedRun &workRun()
    {
        static const SimulatedRun run = simulate(replanning::workBudget(), 0.0);
        return run;
    }

    bool sameTrace(const Trajectory &a, const Trajectory &b)
    {
        return a.size() == b.size() && traceHash(a) == traceHash(b);
    }
} // namespace

TEST(Replay, WorkBudgetRunIsTheSameWithASlowerPlanner)
{
    const SimulatedRun &fast = workRun();
    ASSERT_TRUE(fast.result.planned);
    // The run is one whose searches matter: some run to their budget.
    ASSERT_FALSE(searchesAtBudget(*fast.log).empty());
    const SimulatedRun slow = simulate(replanning::workBudget(), BURN_PER_CHECK);
    EXPECT_TRUE(sameTrace(fast.result.trace, slow.result.trace));
    ASSERT_EQ(fast.log->searches.size(), slow.log->searches.size());
    for (std::size_t i = 0; i < fast.log->searches.size(); ++i)
    {
        EXPECT_EQ(fast.log->searches[i].checks, slow.log->searches[i].checks) << "search " << i;
        EXPECT_EQ(fast.log->searches[i].status, slow.log->searches[i].status) << "search " << i;
    }
    EXPECT_EQ(fast.result.replans, slow.result.replans);
}

TEST(Replay, WorkBudgetRunsOnlyAsMuchWorkAsItsBudget)
{
    // A search that ran to its budget made round(timeLimit * rate) checks, and one the end: the
    // budget, not the host, ended it.
    for (const Search &s : searchesAtBudget(*workRun().log))
        EXPECT_EQ(s.checks,
                  static_cast<unsigned long>(std::lround(s.timeLimit * replanning::WORK_CHECKS_PER_SECOND)) + 1)
            << "limit " << s.timeLimit;
}

TEST(Replay, WorkBudgetRunGivesTheGoldenTraceHash)
{
    // Computed in a Release build; a sanitizer build and any other host give the same bytes.
    EXPECT_EQ(traceHash(workRun().result.trace), GOLDEN_TRACE_HASH)
        << std::hex << "trace hash 0x" << traceHash(workRun().result.trace);
}

TEST(Replay, FewerIterationsGiveAnotherTrace)
{
    // The control: the same run with a quarter of the work per budget (what a four times slower host
    // gets from the clock budget) is a different one, so the comparisons above can fail.
    const SimulatedRun quarter = simulate(replanning::workBudget(replanning::WORK_CHECKS_PER_SECOND / 4.0), 0.0);
    EXPECT_FALSE(sameTrace(workRun().result.trace, quarter.result.trace));
}

TEST(Replay, ClockBudgetSearchesDoFewerIterationsOnASlowerPlanner)
{
    // The clock budget under the same slow-down: the searches that run to their budget do fewer
    // iterations (the burnt CPU time counts in the budget), so the run depends on the host's speed.
    const SimulatedRun fast = simulate(replanning::threadCpuTimeBudget(), 0.0);
    const SimulatedRun slow = simulate(replanning::threadCpuTimeBudget(), CLOCK_BUDGET_BURN_PER_CHECK);
    const std::vector<Search> fastAtBudget = searchesAtBudget(*fast.log), slowAtBudget = searchesAtBudget(*slow.log);
    ASSERT_FALSE(fastAtBudget.empty());
    ASSERT_FALSE(slowAtBudget.empty());
    const auto checksPerSecond = [](const std::vector<Search> &searches)
    {
        double checks = 0.0, seconds = 0.0;
        for (const Search &s : searches)
        {
            checks += static_cast<double>(s.checks);
            seconds += s.timeLimit;
        }
        return checks / seconds;
    };
    EXPECT_LT(checksPerSecond(slowAtBudget), 0.7 * checksPerSecond(fastAtBudget));
    std::printf("clock budget: %.0f checks/s at full speed, %.0f slowed; traces %s\n", checksPerSecond(fastAtBudget),
                checksPerSecond(slowAtBudget), sameTrace(fast.result.trace, slow.result.trace) ? "equal" : "differ");
}
