// CurveBiRRT on the paper's random disk worlds: success rate within a time limit and solve times.
// One benchmark iteration plans every seed once; the figures are counters (success rate, median
// and 90th-percentile time of the solved runs, their median thread CPU time, the CPU time of all
// solves, median nodes and path length); the unsolved seeds are
// listed on stderr. World k is planned with planner seed k + offset: the offsets 0, 1000 and 2000 are
// three independent draws of the planner's randomness on the same 200 worlds, so a change is judged
// on 600 runs, not on which of the slow worlds one draw happens to finish within the limit.
//
//   bench_planner --benchmark_filter=DiskWorld   (3 x 200 seeds x 1 s limit per sampling mode: about
//                                                  a minute each)
//
// Anytime against first solution: every world planned twice with the same planner seed and time budget,
// once stopping at the first solution, once improving until the budget (improvement_time infinite).
// Counters: the success rate of each, and the median and 10th percentile of the length ratio
// anytime / first over the worlds both solved (1: no gain; the first solution is a candidate route,
// so never above 1 for runs that reach it in both).
//
//   bench_planner --benchmark_filter=Anytime     (200 seeds at 10, 50 and 100 ms: about a minute)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <time.h>

#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include "lastmile/core/CpuTime.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

namespace
{
    double quantile(std::vector<double> v, double q)
    {
        if (v.empty())
            return 0.0;
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    }

    /** World \e world's setup with the planner seeded \e plannerSeed, the curve library loaded (outside any timed
     * solve). */
    std::shared_ptr<ompl::geometric::SimpleSetup> diskWorldSetup(int world, unsigned plannerSeed, const char *sampling)
    {
        const lastmile::Scenario sc = lastmile::makeDiskWorld(static_cast<std::uint64_t>(world));
        auto ss = lastmile::makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<lastmile::CurveBiRRT>(ss->getPlanner());
        planner->setSeed(plannerSeed);
        planner->setSampling(sampling);
        ss->setup();
        return ss;
    }

    lastmile::CurveBiRRT &curveBiRRT(const ompl::geometric::SimpleSetup &ss)
    {
        return *std::dynamic_pointer_cast<lastmile::CurveBiRRT>(ss.getPlanner());
    }

    void runDiskWorlds(benchmark::State &state, const char *sampling)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        const int seeds = static_cast<int>(state.range(0));
        const double timeLimit = static_cast<double>(state.range(1)) / 1000.0;
        const auto seedOffset = static_cast<unsigned>(state.range(2));
        std::vector<double> times, cpuTimes, nodes, lengths;
        double totalCpu = 0.0;
        int solved = 0;
        std::string unsolved; // listed on stderr: which worlds fail matters more than how many
        for (auto _ : state)
        {
            times.clear();
            cpuTimes.clear();
            totalCpu = 0.0;
            nodes.clear();
            lengths.clear();
            solved = 0;
            unsolved.clear();
            for (int seed = 1; seed <= seeds; ++seed)
            {
                const auto ss = diskWorldSetup(seed, static_cast<unsigned>(seed) + seedOffset, sampling);
                const lastmile::CurveBiRRT *planner = &curveBiRRT(*ss);
                const auto t0 = std::chrono::steady_clock::now();
                const double cpu0 = lastmile::threadCpuSeconds();
                const bool ok = ss->solve(timeLimit) == ompl::base::PlannerStatus::EXACT_SOLUTION;
                const double cpu = lastmile::threadCpuSeconds() - cpu0;
                const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                totalCpu += cpu;
                if (!ok)
                {
                    unsolved += " " + std::to_string(seed);
                    continue;
                }
                ++solved;
                times.push_back(dt);
                cpuTimes.push_back(cpu);
                nodes.push_back(static_cast<double>(planner->nodeCount()));
                lengths.push_back(lastmile::totalLength(planner->solutionSegments()));
            }
        }
        std::fprintf(stderr, "%s, planner seed offset %u: unsolved worlds:%s\n", sampling, seedOffset,
                     unsolved.empty() ? " none" : unsolved.c_str());
        state.counters["success_rate"] = static_cast<double>(solved) / seeds;
        state.counters["median_time_ms"] = 1000.0 * quantile(times, 0.5);
        state.counters["p90_time_ms"] = 1000.0 * quantile(times, 0.9);
        state.counters["median_cpu_ms"] = 1000.0 * quantile(cpuTimes, 0.5);
        state.counters["total_cpu_s"] = totalCpu;
        state.counters["median_nodes"] = quantile(nodes, 0.5);
        state.counters["median_length_m"] = quantile(lengths, 0.5);
    }

    /** Length of world \e world's solution within \e timeLimit s (anytime or first); NaN when unsolved. */
    double solvedLength(int world, double timeLimit, bool anytime)
    {
        const auto ss = diskWorldSetup(world, static_cast<unsigned>(world), "gmm");
        lastmile::CurveBiRRT &planner = curveBiRRT(*ss);
        if (anytime)
            planner.setImprovementTime(std::numeric_limits<double>::infinity());
        if (ss->solve(timeLimit) != ompl::base::PlannerStatus::EXACT_SOLUTION)
            return std::numeric_limits<double>::quiet_NaN();
        return lastmile::totalLength(planner.solutionSegments());
    }

    void BM_CurveBiRRTAnytimeDiskWorld(benchmark::State &state)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        const int seeds = static_cast<int>(state.range(0));
        const double budget = static_cast<double>(state.range(1)) / 1000.0;
        std::vector<double> ratios;
        int firstSolved = 0, anytimeSolved = 0;
        for (auto _ : state)
        {
            ratios.clear();
            firstSolved = anytimeSolved = 0;
            for (int world = 1; world <= seeds; ++world)
            {
                const double first = solvedLength(world, budget, false);
                const double best = solvedLength(world, budget, true);
                firstSolved += std::isnan(first) ? 0 : 1;
                anytimeSolved += std::isnan(best) ? 0 : 1;
                if (!std::isnan(first) && !std::isnan(best))
                    ratios.push_back(best / first);
            }
        }
        state.counters["first_success_rate"] = static_cast<double>(firstSolved) / seeds;
        state.counters["anytime_success_rate"] = static_cast<double>(anytimeSolved) / seeds;
        state.counters["median_length_ratio"] = quantile(ratios, 0.5);
        state.counters["p10_length_ratio"] = quantile(ratios, 0.1);
    }

    void BM_CurveBiRRTDiskWorldGmm(benchmark::State &state)
    {
        runDiskWorlds(state, "gmm");
    }
    void BM_CurveBiRRTDiskWorldRandom(benchmark::State &state)
    {
        runDiskWorlds(state, "random");
    }
} // namespace

// Arguments: seeds, time limit in ms, planner seed offset.
BENCHMARK(BM_CurveBiRRTDiskWorldGmm)
    ->ArgsProduct({{200}, {1000}, {0, 1000, 2000}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_CurveBiRRTDiskWorldRandom)
    ->ArgsProduct({{200}, {1000}, {0, 1000, 2000}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
// Arguments: seeds, time budget in ms.
BENCHMARK(BM_CurveBiRRTAnytimeDiskWorld)->ArgsProduct({{200}, {10, 50, 100}})->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
