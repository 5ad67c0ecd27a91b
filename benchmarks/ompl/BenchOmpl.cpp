// OMPL benchmark campaign: the paper's sampling study (Fig. 6(b)) and a comparison with
// OMPL's car planners on the same worlds with the same three-circle validity checking.
//
//   bench_ompl [--quick] [--out DIR] [--runs N] [--ref-runs N] [--extra-runs N] [--time S]
//              [--long-time S] [--seed N] [--scenarios DIR] [--headings 90,80,..|none]
//              [--extra-worlds corridor_90,parking_lot,grid_map|none]
//              [--groups lastmile,reedsshepp,dubins,reference] [--param NAME=VALUE ...]
//
// Writes OMPL .log files into DIR (one per world, heading difference and planner group); turn them
// into Planner Arena's SQLite database with `ompl_benchmark_statistics DIR/*.log -d results.db`,
// and into the figure and table with scripts/benchmark_report.py (scripts/benchmark_ompl.sh runs all).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

#include "BenchArgs.h"
#include "PathMetrics.h"
#include "Se2Setup.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace
{
    using lastmile::CollisionWorld;
    using lastmile::Scenario;
    using lastmile::bench::parseCount;
    using lastmile::bench::parsePositive;
    using lastmile::bench::splitList;

    /** Spacing of the samples the per-run metrics are computed on, and of OMPL's motion checks, m. */
    constexpr double SAMPLE_SPACING = 0.05;

    struct Options
    {
        bool quick{false};
        std::string outDir{"ompl_benchmark"};
        std::string scenarioDir{LASTMILE_SCENARIO_DIR};
        int runs{20};        ///< disk worlds per heading difference (lastmile and RRTConnect)
        int refRuns{3};      ///< of those, worlds also given to RRT* and BIT* (long limit)
        int extraRuns{8};    ///< runs per extra world (lastmile and RRTConnect)
        int extraRefRuns{3}; ///< runs per extra world for RRT* and BIT*
        double time{1.0};
        double longTime{3.0};
        unsigned int seed{42};
        std::vector<int> headings{90, 80, 70, 60, 50, 40, 30, 20, 10, 0};
        std::vector<std::string> extraWorlds{"corridor_90", "parking_lot", "grid_map"};
        /** Planner groups to run, each writing its own log: scripts/benchmark_ompl.sh runs one per process. */
        std::vector<std::string> groups{"lastmile", "reedsshepp", "dubins", "reference"};
        /** CurveBiRRT parameters (its declared OMPL parameters, e.g. gmm_probability=0.5) for both modes. */
        std::vector<std::pair<std::string, std::string>> params;

        bool hasGroup(const std::string &group) const
        {
            return std::find(groups.begin(), groups.end(), group) != groups.end();
        }
    };

    /** The world of run \e index (0-based) of an experiment. */
    using WorldSource = std::function<Scenario(int index)>;

    /** One experiment: a world family (fresh world per run or a fixed scenario) and its metadata. */
    struct Experiment
    {
        std::string name;
        WorldSource world;
        bool hasHeading{false};
        int headingDifferenceDeg{0};
        int runs{0};
        int refRuns{0};
        bool freshWorlds{false}; ///< a new seeded world per run (else one fixed world, seeds vary the planners)
    };

    enum class Family
    {
        LASTMILE,
        REEDS_SHEPP,
        DUBINS
    };

    /** State shared by the pre- and post-run events of one Benchmark. */
    struct RunContext
    {
        std::shared_ptr<CollisionWorld> world;
        WorldSource source;
        Family family{Family::LASTMILE};
        double turningRadius{4.0};
        std::shared_ptr<ob::StateSpace> space;
        std::map<std::string, int> runIndex; ///< next run per planner name
        int currentIndex{0};
        std::chrono::steady_clock::time_point started;
        std::atomic<double> firstSolution{-1.0};
    };

    void addRunMetrics(RunContext &ctx, const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
    {
        run["world seed INTEGER"] = std::to_string(ctx.currentIndex + 1);
        const ob::ProblemDefinitionPtr &pdef = planner->getProblemDefinition();
        if (ctx.family == Family::LASTMILE)
            run["tree nodes INTEGER"] =
                std::to_string(std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner)->nodeCount());
        else
            run["tree nodes INTEGER"] = run["graph states INTEGER"];
        if (!pdef->hasExactSolution())
            return;

        std::vector<lastmile::bench::PathSample> samples;
        if (ctx.family == Family::LASTMILE)
        {
            samples = lastmile::bench::sampleCurvePath(
                std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner)->solutionSegments(), SAMPLE_SPACING);
        }
        else
        {
            const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
            if (!path)
                return;
            if (ctx.family == Family::DUBINS)
                samples = lastmile::bench::sampleDubinsPath(*ctx.space->as<ob::DubinsStateSpace>(), ctx.turningRadius,
                                                            *path, SAMPLE_SPACING);
            else
                samples = lastmile::bench::sampleReedsSheppPath(*ctx.space->as<ob::ReedsSheppStateSpace>(),
                                                                ctx.turningRadius, *path, SAMPLE_SPACING);
        }
        if (samples.empty())
            return;
        const lastmile::bench::PathMetrics m = lastmile::bench::measurePath(samples, *ctx.world);
        run["path length REAL"] = ompl::toString(m.length);
        run["max curvature REAL"] = ompl::toString(m.maxCurvature);
        run["max curvature jump REAL"] = ompl::toString(m.maxCurvatureJump);
        run["min clearance REAL"] = ompl::toString(m.minClearance);
        run["cusps INTEGER"] = std::to_string(m.cusps);
        // Planners that stop at their first solution report nothing intermediate: their time is it.
        const double first = ctx.firstSolution.load();
        run["time to first solution REAL"] = first >= 0.0 ? ompl::toString(first) : run["time REAL"];
    }

    /** A Benchmark over \e ss whose pre-run event loads run i's world and post-run event adds our columns. */
    void runBenchmark(og::SimpleSetup &ss, const std::shared_ptr<RunContext> &ctx, const Experiment &ex,
                      const std::vector<ob::PlannerPtr> &planners, double maxTime, int runs, const std::string &file)
    {
        ot::Benchmark b(ss, ex.name);
        if (ex.hasHeading)
            b.addExperimentParameter("heading_difference_deg", "INTEGER", std::to_string(ex.headingDifferenceDeg));
        b.addExperimentParameter("fresh_worlds", "BOOLEAN", ex.freshWorlds ? "1" : "0");
        for (const ob::PlannerPtr &p : planners)
            b.addPlanner(p);
        ss.getProblemDefinition()->setIntermediateSolutionCallback(
            [ctx](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost)
            {
                if (ctx->firstSolution.load() < 0.0)
                    ctx->firstSolution =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx->started).count();
            });
        b.setPreRunEvent(
            [ctx](const ob::PlannerPtr &planner)
            {
                const int index = ctx->runIndex[planner->getName()]++;
                ctx->currentIndex = index;
                *ctx->world = CollisionWorld(ctx->source(index));
                if (auto curve = std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner))
                    curve->setSeed(static_cast<unsigned>(index + 1));
                ctx->firstSolution = -1.0;
                ctx->started = std::chrono::steady_clock::now();
            });
        b.setPostRunEvent([ctx](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
                          { addRunMetrics(*ctx, planner, run); });
        ot::Benchmark::Request req(maxTime, 4096.0, static_cast<unsigned>(runs), 0.05, true, false, false);
        b.benchmark(req);
        b.saveResultsToFile(file.c_str());
    }

    std::shared_ptr<RunContext> makeContext(const Experiment &ex, Family family)
    {
        auto ctx = std::make_shared<RunContext>();
        const Scenario first = ex.world(0);
        ctx->world = std::make_shared<CollisionWorld>(first);
        ctx->source = ex.world;
        ctx->family = family;
        ctx->turningRadius = 1.0 / first.vehicle.maxCurvature;
        return ctx;
    }

    /** An SE(2) car setup (Dubins or Reeds-Shepp) with the three-circle checker over ctx's world. */
    std::shared_ptr<og::SimpleSetup> makeSe2Setup(const Scenario &sc, RunContext &ctx, bool longReference)
    {
        if (ctx.family == Family::DUBINS)
            ctx.space = std::make_shared<ob::DubinsStateSpace>(ctx.turningRadius);
        else
            ctx.space = std::make_shared<ob::ReedsSheppStateSpace>(ctx.turningRadius);
        // With longReference RRT* and BIT* refine for the whole (long) limit.
        return lastmile::bench::makeSe2Setup(sc, ctx.space, ctx.world, SAMPLE_SPACING, longReference);
    }

    void runExperiment(const Experiment &ex, const Options &opt)
    {
        const std::string tag =
            opt.outDir + "/" + ex.name + (ex.hasHeading ? "_h" + std::to_string(ex.headingDifferenceDeg) : "");
        const Scenario first = ex.world(0);

        if (opt.hasGroup("lastmile"))
        { // lastmile: CurveBiRRT with GMM and with random sampling
            auto ctx = makeContext(ex, Family::LASTMILE);
            auto ss = lastmile::makeScenarioSetup(first);
            const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
            si->setStateValidityChecker(std::make_shared<lastmile::FootprintValidityChecker>(si, ctx->world));
            si->setMotionValidator(std::make_shared<lastmile::CurveMotionValidator>(si, ctx->world));
            std::vector<ob::PlannerPtr> planners;
            for (const char *mode : {"gmm", "random"})
            {
                auto p = std::make_shared<lastmile::CurveBiRRT>(si);
                for (const auto &[name, value] : opt.params)
                    if (!p->params().setParam(name, value))
                        throw std::invalid_argument("--param " + name + "=" + value +
                                                    ": not a CurveBiRRT parameter or a bad value");
                p->setSampling(mode);
                p->setName(std::string("CurveBiRRT_") + mode);
                planners.push_back(p);
            }
            runBenchmark(*ss, ctx, ex, planners, opt.time, ex.runs, tag + "_lastmile.log");
        }
        for (Family family : {Family::REEDS_SHEPP, Family::DUBINS})
        {
            if (!opt.hasGroup(family == Family::DUBINS ? "dubins" : "reedsshepp"))
                continue;
            auto ctx = makeContext(ex, family);
            auto ss = makeSe2Setup(first, *ctx, false);
            auto p = std::make_shared<og::RRTConnect>(ss->getSpaceInformation());
            p->setName(family == Family::DUBINS ? "RRTConnect_Dubins" : "RRTConnect_ReedsShepp");
            runBenchmark(*ss, ctx, ex, {p}, opt.time, ex.runs,
                         tag + (family == Family::DUBINS ? "_dubins.log" : "_reedsshepp.log"));
        }
        if (ex.refRuns > 0 && opt.hasGroup("reference"))
        {
            auto ctx = makeContext(ex, Family::DUBINS);
            auto ss = makeSe2Setup(first, *ctx, true);
            auto rrtStar = std::make_shared<og::RRTstar>(ss->getSpaceInformation());
            rrtStar->setName("RRTstar_Dubins");
            auto bitStar = std::make_shared<og::BITstar>(ss->getSpaceInformation());
            bitStar->setName("BITstar_Dubins");
            runBenchmark(*ss, ctx, ex, {rrtStar, bitStar}, opt.longTime, ex.refRuns, tag + "_dubins_long.log");
        }
    }

    Options parseOptions(int argc, char **argv)
    {
        Options opt;
        std::vector<std::string> args(argv + 1, argv + argc);
        for (const std::string &a : args)
            if (a == "--quick")
            {
                opt.quick = true;
                opt.runs = 2;
                opt.refRuns = 1;
                opt.extraRuns = 1;
                opt.extraRefRuns = 1;
                opt.time = 0.3;
                opt.longTime = 0.5;
                opt.headings = {90, 40, 0};
            }
        for (std::size_t i = 0; i < args.size(); ++i)
        {
            const std::string &a = args[i];
            if (a == "--quick")
                continue;
            if (a == "--help" || a == "-h")
                throw std::invalid_argument("");
            if (i + 1 >= args.size())
                throw std::invalid_argument("unknown option or missing value: '" + a + "'");
            const std::string &v = args[++i];
            if (a == "--out")
                opt.outDir = v;
            else if (a == "--scenarios")
                opt.scenarioDir = v;
            else if (a == "--runs")
                opt.runs = parseCount(a, v, 1);
            else if (a == "--ref-runs")
                opt.refRuns = parseCount(a, v, 1);
            else if (a == "--extra-runs")
                opt.extraRuns = parseCount(a, v, 1);
            else if (a == "--time")
                opt.time = parsePositive(a, v);
            else if (a == "--long-time")
                opt.longTime = parsePositive(a, v);
            else if (a == "--headings")
            {
                opt.headings.clear();
                for (const std::string &h : splitList(v))
                {
                    std::size_t used = 0;
                    int deg = -1;
                    try
                    {
                        deg = std::stoi(h, &used);
                    }
                    catch (const std::exception &)
                    {
                        used = 0;
                    }
                    if (h.empty() || used != h.size() || deg < 0 || deg > 180)
                        throw std::invalid_argument("--headings needs degrees in [0, 180] separated by commas, got '" +
                                                    v + "'");
                    opt.headings.push_back(deg);
                }
            }
            else if (a == "--extra-worlds")
                opt.extraWorlds = splitList(v);
            else if (a == "--param")
            {
                const std::size_t eq = v.find('=');
                if (eq == std::string::npos || eq == 0)
                    throw std::invalid_argument("--param needs NAME=VALUE, got '" + v + "'");
                opt.params.emplace_back(v.substr(0, eq), v.substr(eq + 1));
            }
            else if (a == "--groups")
            {
                opt.groups = splitList(v);
                for (const std::string &g : opt.groups)
                    if (g != "lastmile" && g != "reedsshepp" && g != "dubins" && g != "reference")
                        throw std::invalid_argument(
                            "--groups takes lastmile, reedsshepp, dubins, reference or none, got '" + g + "'");
            }
            else if (a == "--seed")
                opt.seed = static_cast<unsigned>(parseCount(a, v, 1));
            else
                throw std::invalid_argument("unknown option '" + a + "'");
        }
        opt.refRuns = std::min(opt.refRuns, opt.runs);
        opt.extraRefRuns = std::min(opt.extraRefRuns, opt.extraRuns);
        return opt;
    }
} // namespace

int main(int argc, char **argv)
{
    Options opt;
    try
    {
        opt = parseOptions(argc, argv);
    }
    catch (const std::invalid_argument &e)
    {
        if (*e.what())
            std::cerr << "bench_ompl: " << e.what() << "\n";
        std::cerr
            << "usage: bench_ompl [--quick] [--out DIR] [--runs N] [--ref-runs N] [--extra-runs N]\n"
               "                  [--time S] [--long-time S] [--seed N] [--scenarios DIR]\n"
               "                  [--headings 90,80,...|none] [--extra-worlds corridor_90,parking_lot,grid_map|none]\n"
               "                  [--groups lastmile,reedsshepp,dubins,reference|none] [--param NAME=VALUE ...]\n";
        return *e.what() ? 2 : 0;
    }
    ompl::RNG::setSeed(opt.seed);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    { // a usage error, before any log is written
        const auto probeSetup = lastmile::makeScenarioSetup(lastmile::makeDiskWorld(1));
        lastmile::CurveBiRRT probe(probeSetup->getSpaceInformation());
        for (const auto &[name, value] : opt.params)
            if (!probe.params().setParam(name, value))
            {
                std::cerr << "bench_ompl: --param " << name << "=" << value
                          << ": not a CurveBiRRT parameter or a bad value\n";
                return 2;
            }
    }
    try
    {
        std::filesystem::create_directories(opt.outDir);
        std::vector<Experiment> experiments;
        for (int h : opt.headings)
        {
            // Heading difference h between start and goal (45 deg): start heading 45 - h deg.
            const double startHeading = (45.0 - h) * M_PI / 180.0;
            Experiment ex;
            ex.name = "disk_world";
            ex.world = [startHeading](int i)
            { return lastmile::makeDiskWorld(static_cast<std::uint64_t>(i + 1), startHeading); };
            ex.hasHeading = true;
            ex.headingDifferenceDeg = h;
            ex.runs = opt.runs;
            ex.refRuns = opt.refRuns;
            ex.freshWorlds = true;
            experiments.push_back(ex);
        }
        for (const std::string &name : opt.extraWorlds)
        {
            const Scenario sc = lastmile::loadScenario(opt.scenarioDir + "/" + name + ".json");
            Experiment ex;
            ex.name = name;
            ex.world = [sc](int) { return sc; };
            ex.runs = opt.extraRuns;
            ex.refRuns = opt.extraRefRuns;
            experiments.push_back(ex);
        }
        for (const Experiment &ex : experiments)
            runExperiment(ex, opt);
    }
    catch (const std::exception &e)
    {
        std::cerr << "bench_ompl: " << e.what() << "\n";
        return 1;
    }
    std::cout << "bench_ompl: logs written to " << opt.outDir << "\n";
    return 0;
}
