// Cost over time: OMPL Benchmark campaigns (ompl::tools::Benchmark) that record each planner's
// best-cost progress property every 10 ms up to --time s, on a few worlds.
//
//   bench_cost_over_time [--disk N] [--generated N] [--scenarios DIR|none] [--time S] [--runs N]
//                        [--out DIR] [--seed N]
//
// Logs per world (a Benchmark has one setup, so one state space): DIR/<world>_curvature.log
// (CurveBiRRT configured as planScenario()'s default options, its first solution, and anytime for the
// whole time; the Benchmark runs the planner alone, without planScenario()'s shortcut),
// DIR/<world>_abitstar_run<k>.log and DIR/<world>_aitstar_run<k>.log (on DubinsStateSpace, a fresh
// planner per run) and DIR/<world>_reedsshepp.log (RRTConnect, simplified by the Benchmark after its
// run). Every Benchmark runs in a child process; one that ends abnormally leaves no log and a line on
// stderr. CurveBiRRT reports "best cost REAL", OMPL's planners their own best-cost
// property. scripts/plot_cost_over_time.py turns the logs into a figure.
// Exit status: 0 done, 1 a world or file could not be used, 2 a usage error.
#include <filesystem>
#include <functional>
#include <iostream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

#include "../ompl/BenchArgs.h"
#include "../ompl/Se2Setup.h"
#include "Isolated.h"
#include "QualityWorlds.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace
{
    using lastmile::Scenario;

    /** Period of the progress records, s. */
    constexpr double UPDATE_PERIOD = 0.01;
    /** Spacing of OMPL's motion checks on the Dubins and Reeds-Shepp curves, m. */
    constexpr double MOTION_CHECK_SPACING = 0.05;

    struct Options
    {
        lastmile::bench::WorldSelection worlds{1, 1, "none"};
        double time{1.0};
        int runs{5};
        std::string outDir{"cost_over_time"};
        unsigned int seed{42};
    };

    /**
     * \brief An OMPL planner that offers the Benchmark only its best-cost progress properties: the
     * Benchmark reads them from another thread while the planner runs, and ABIT*'s and AIT*'s other
     * properties walk their graphs.
     */
    template <class P>
    class BestCostProgressOnly : public P
    {
    public:
        explicit BestCostProgressOnly(const ob::SpaceInformationPtr &si) : P(si)
        {
            auto &properties = this->plannerProgressProperties_;
            for (auto it = properties.begin(); it != properties.end();)
                it = it->first.rfind("best cost", 0) == 0 ? std::next(it) : properties.erase(it);
        }
    };

    /** Makes the planners of one Benchmark: fresh ones for each run when the Benchmark has one run. */
    using PlannerFactory = std::function<std::vector<ob::PlannerPtr>(const ob::SpaceInformationPtr &)>;

    /**
     * \brief Runs the planners \e make gives on \e ss for \e runs runs of opt.time s and writes the log
     * \e file, in a child process (runIsolated()): a planner that aborts costs this log, not the campaign.
     */
    void runBenchmark(og::SimpleSetup &ss, const std::string &experiment, const PlannerFactory &make, int runs,
                      int firstSeed, const Options &opt, bool simplify, const std::string &file)
    {
        const ompl::RNG advance; // a child of its own seeds (see bench_path_quality's isolated())
        (void)advance;
        std::string output, why;
        const bool ok = lastmile::bench::runIsolated(
            [&]
            {
                ot::Benchmark b(ss, experiment);
                for (const ob::PlannerPtr &p : make(ss.getSpaceInformation()))
                    b.addPlanner(p);
                auto runIndex = std::make_shared<int>(0);
                b.setPreRunEvent(
                    [runIndex, runs, firstSeed](const ob::PlannerPtr &planner)
                    {
                        if (auto curve = std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner))
                            curve->setSeed(static_cast<unsigned>(firstSeed + *runIndex % runs));
                        ++*runIndex;
                    });
                const ot::Benchmark::Request req(opt.time, 4096.0, static_cast<unsigned>(runs), UPDATE_PERIOD, false,
                                                 false, simplify);
                b.benchmark(req);
                if (!b.saveResultsToFile(file.c_str()))
                    throw std::runtime_error(file + ": cannot write the log");
                return std::string("ok");
            },
            output, why);
        if (!ok)
        {
            std::filesystem::remove(file);
            std::cerr << "bench_cost_over_time: " << file << ": the run ended abnormally (" << why << "); no log\n";
        }
    }

    std::shared_ptr<lastmile::CurveBiRRT> curvePlanner(const ob::SpaceInformationPtr &si, const std::string &name,
                                                       const std::string &sampling, double improvementTime)
    {
        auto p = std::make_shared<lastmile::CurveBiRRT>(si);
        p->setName(name);
        p->setSampling(sampling);
        p->setImprovementTime(improvementTime);
        return p;
    }

    void runWorld(const Scenario &sc, const Options &opt)
    {
        const std::string tag = opt.outDir + "/" + sc.name;
        { // lastmile's space: the planner as planScenario() configures it, its first solution, anytime
            const auto ss = lastmile::makeScenarioSetup(sc);
            const lastmile::ScenarioPlanningOptions defaults;
            const auto make = [&](const ob::SpaceInformationPtr &si) -> std::vector<ob::PlannerPtr>
            {
                return {curvePlanner(si, "lastmile", defaults.sampling, defaults.improvementTime),
                        curvePlanner(si, "lastmile_first_solution", defaults.sampling, 0.0),
                        curvePlanner(si, "CurveBiRRT_anytime", defaults.sampling, opt.time)};
            };
            runBenchmark(*ss, sc.name, make, opt.runs, 1, opt, false, tag + "_curvature.log");
        }
        const double rho = 1.0 / sc.vehicle.maxCurvature;
        const auto world = std::make_shared<lastmile::CollisionWorld>(sc);
        { // ABIT* and AIT*: a fresh planner per run and a log per planner and run
            const auto ss = lastmile::bench::makeSe2Setup(sc, std::make_shared<ob::DubinsStateSpace>(rho), world,
                                                          MOTION_CHECK_SPACING, true);
            for (int run = 1; run <= opt.runs; ++run)
            {
                runBenchmark(
                    *ss, sc.name,
                    [](const ob::SpaceInformationPtr &si) -> std::vector<ob::PlannerPtr>
                    {
                        auto p = std::make_shared<BestCostProgressOnly<og::ABITstar>>(si);
                        p->setName("ABITstar_Dubins");
                        return {p};
                    },
                    1, run, opt, false, tag + "_abitstar_run" + std::to_string(run) + ".log");
                runBenchmark(
                    *ss, sc.name,
                    [](const ob::SpaceInformationPtr &si) -> std::vector<ob::PlannerPtr>
                    {
                        auto p = std::make_shared<BestCostProgressOnly<og::AITstar>>(si);
                        p->setName("AITstar_Dubins");
                        return {p};
                    },
                    1, run, opt, false, tag + "_aitstar_run" + std::to_string(run) + ".log");
            }
        }
        {
            const auto ss = lastmile::bench::makeSe2Setup(sc, std::make_shared<ob::ReedsSheppStateSpace>(rho), world,
                                                          MOTION_CHECK_SPACING, false);
            runBenchmark(
                *ss, sc.name,
                [](const ob::SpaceInformationPtr &si) -> std::vector<ob::PlannerPtr>
                {
                    auto p = std::make_shared<og::RRTConnect>(si);
                    p->setName("RRTConnect_ReedsShepp");
                    return {p};
                },
                opt.runs, 1, opt, true, tag + "_reedsshepp.log");
        }
    }

    Options parseOptions(int argc, char **argv)
    {
        using lastmile::bench::parseCount;
        using lastmile::bench::parsePositive;
        Options opt;
        lastmile::bench::parseFlags(argc, argv,
                                    [&opt](const std::string &a, const std::string &v)
                                    {
                                        if (a == "--time")
                                            opt.time = parsePositive(a, v);
                                        else if (a == "--runs")
                                            opt.runs = parseCount(a, v, 1);
                                        else if (a == "--out")
                                            opt.outDir = v;
                                        else if (a == "--seed")
                                            opt.seed = static_cast<unsigned>(parseCount(a, v, 1));
                                        else
                                            return lastmile::bench::applyWorldFlag(opt.worlds, a, v);
                                        return true;
                                    });
        return opt;
    }

    int run(const Options &opt)
    {
        ompl::RNG::setSeed(opt.seed);
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        std::filesystem::create_directories(opt.outDir);
        for (const lastmile::bench::QualityWorld &w : lastmile::bench::qualityWorlds(opt.worlds))
            runWorld(w.scenario, opt);
        std::cout << "bench_cost_over_time: logs written to " << opt.outDir << "\n";
        return 0;
    }
} // namespace

int main(int argc, char **argv)
{
    Options opt;
    return lastmile::bench::benchMain(
        "bench_cost_over_time",
        "usage: bench_cost_over_time [--disk N] [--generated N] [--scenarios DIR|none] [--time S]\n"
        "                            [--runs N] [--out DIR] [--seed N]\n",
        [&] { opt = parseOptions(argc, argv); }, [&] { return run(opt); });
}
