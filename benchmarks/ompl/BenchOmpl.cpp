// OMPL benchmark campaigns: the paper's sampling study (Fig. 6(b)) and a comparison with OMPL's car
// planners on the same worlds with the same three-circle validity checking; with --reversing, CurveBiRRT
// with reversing (its first solution, and lastmile's default pipeline in the same budget) against OMPL's
// Reeds-Shepp planners on the shipped reversing scenarios and generated parking worlds (a summary table in
// DIR/reversing_summary.md).
//
//   bench_ompl [--quick] [--out DIR] [--runs N] [--ref-runs N] [--extra-runs N] [--time S]
//              [--long-time S] [--seed N] [--scenarios DIR] [--headings 90,80,..|none]
//              [--extra-worlds corridor_90,parking_lot,grid_map|none]
//              [--groups lastmile,reedsshepp,dubins,reference] [--param NAME=VALUE ...]
//   bench_ompl --reversing [--quick] [--out DIR] [--time S] [--seed N] [--scenarios DIR] [--shipped-runs N]
//              [--parking-worlds N] [--parking-seed N] [--parking-runs N] [--groups lastmile,reedsshepp]
//              [--parking-kinds reverse_bay,parallel_gap,dead_end]
//
// Writes OMPL .log files into DIR (one per world, heading difference and planner group); turn them
// into Planner Arena's SQLite database with `ompl_benchmark_statistics DIR/*.log -d results.db`,
// and into the figure and table with scripts/benchmark_report.py (scripts/benchmark_ompl.sh runs all).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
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

#include "lastmile/core/CpuTime.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/GeneratedParking.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

#include "BITstarWithoutProgress.h"
#include "BenchArgs.h"
#include "ImprovingCurveBiRRT.h"
#include "PathMetrics.h"
#include "QualityMetrics.h"
#include "Se2Setup.h"
#include "SimplifyingRRTConnect.h"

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
    /** First seed of the held-out parking worlds the reported reversing figures use (seeds below it tune). */
    constexpr unsigned int HELD_OUT_PARKING_SEED = 1001;
    /** The shipped scenarios that need reversing. */
    const char *const REVERSING_SCENARIOS[] = {"three_point_turn", "reverse_bay_parking", "parallel_parking"};

    /** The toString() names of every ParkingKind. */
    std::vector<std::string> parkingKindNames()
    {
        std::vector<std::string> names;
        for (int k = 0; k < lastmile::PARKING_KIND_COUNT; ++k)
            names.emplace_back(lastmile::toString(static_cast<lastmile::ParkingKind>(k)));
        return names;
    }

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
        /** The reversing campaign instead: the shipped reversing scenarios and generated parking worlds. */
        bool reversing{false};
        int shippedRuns{10}; ///< runs per shipped reversing scenario (0: none)
        /** Generated parking kinds to run (toString() names); seeds of other kinds are skipped. */
        std::vector<std::string> parkingKinds{parkingKindNames()};
        int parkingWorlds{30}; ///< generated parking worlds (seeds parkingSeed, parkingSeed + 1, ...)
        int parkingRuns{5};    ///< runs per generated parking world
        unsigned int parkingSeed{HELD_OUT_PARKING_SEED};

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
        /** The thread's CPU time at the run's start (the solves run in this thread, useThreads off), s. */
        double startedCpu{0.0};
        /** The thread's CPU time from the run's start to the first solution, s. */
        std::atomic<double> firstSolutionCpu{-1.0};
    };

    /** The tree nodes of a lastmile planner (CurveBiRRT or ImprovingCurveBiRRT, its first search's). */
    unsigned long lastmileNodeCount(const ob::PlannerPtr &planner)
    {
        if (const auto improving = std::dynamic_pointer_cast<lastmile::bench::ImprovingCurveBiRRT>(planner))
            return improving->nodeCount();
        return std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner)->nodeCount();
    }

    /** The path of a lastmile planner (CurveBiRRT or ImprovingCurveBiRRT) as its edges. */
    const std::vector<lastmile::CurveSegment> &lastmileSegments(const ob::PlannerPtr &planner)
    {
        if (const auto improving = std::dynamic_pointer_cast<lastmile::bench::ImprovingCurveBiRRT>(planner))
            return improving->solutionSegments();
        return std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner)->solutionSegments();
    }

    /** The pipeline's own figures of a solved ImprovingCurveBiRRT run (nothing for other planners). */
    void addImprovementMetrics(const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
    {
        const auto improving = std::dynamic_pointer_cast<lastmile::bench::ImprovingCurveBiRRT>(planner);
        if (!improving || !improving->lastPlan().solved())
            return;
        const lastmile::ScenarioPlan &plan = improving->lastPlan();
        run["first path length REAL"] = ompl::toString(plan.firstPathLength);
        run["search path length REAL"] = ompl::toString(plan.rawLength);
        run["search time REAL"] = ompl::toString(plan.solveMs / 1000.0);
        run["shortcut time REAL"] = ompl::toString(plan.shortcutMs / 1000.0);
        run["optimize time REAL"] = ompl::toString(plan.optimizeMs / 1000.0);
    }

    void addRunMetrics(RunContext &ctx, const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
    {
        run["world seed INTEGER"] = std::to_string(ctx.currentIndex + 1);
        const ob::ProblemDefinitionPtr &pdef = planner->getProblemDefinition();
        if (ctx.family == Family::LASTMILE)
            run["tree nodes INTEGER"] = std::to_string(lastmileNodeCount(planner));
        else
            run["tree nodes INTEGER"] = run["graph states INTEGER"];
        if (!pdef->hasExactSolution())
            return;
        const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        if (!path)
            return;
        // The path as the problem definition holds it, checked with the setup's own validators.
        run["path valid BOOLEAN"] = path->check() ? "1" : "0";

        std::vector<lastmile::bench::PathSample> samples;
        if (ctx.family == Family::LASTMILE)
            samples = lastmile::bench::sampleCurvePath(lastmileSegments(planner), SAMPLE_SPACING);
        else if (ctx.family == Family::DUBINS)
            samples = lastmile::bench::sampleDubinsPath(*ctx.space->as<ob::DubinsStateSpace>(), ctx.turningRadius,
                                                        *path, SAMPLE_SPACING);
        else
            samples = lastmile::bench::sampleReedsSheppPath(*ctx.space->as<ob::ReedsSheppStateSpace>(),
                                                            ctx.turningRadius, *path, SAMPLE_SPACING);
        if (samples.empty())
            return;
        const lastmile::bench::PathMetrics m = lastmile::bench::measurePath(samples, *ctx.world);
        run["path length REAL"] = ompl::toString(m.length);
        run["max curvature REAL"] = ompl::toString(m.maxCurvature);
        run["max curvature jump REAL"] = ompl::toString(m.maxCurvatureJump);
        run["min clearance REAL"] = ompl::toString(m.minClearance);
        run["cusps INTEGER"] = std::to_string(m.cusps);
        run["curvature jumps INTEGER"] = std::to_string(lastmile::bench::curvatureJumps(samples));
        // Planners that stop at their first solution report nothing intermediate: their time is it.
        const double first = ctx.firstSolution.load();
        run["time to first solution REAL"] = first >= 0.0 ? ompl::toString(first) : run["time REAL"];
        // Its CPU share: on a shared machine the wall time also holds the time other work had the core.
        if (const double cpu = ctx.firstSolutionCpu.load(); cpu >= 0.0)
            run["cpu to first solution REAL"] = ompl::toString(cpu);
        addImprovementMetrics(planner, run);
    }

    /**
     * A Benchmark over \e ss whose pre-run event loads run i's world and post-run event adds our columns;
     * returns what it recorded.
     */
    ot::Benchmark::CompleteExperiment runBenchmark(og::SimpleSetup &ss, const std::shared_ptr<RunContext> &ctx,
                                                   const Experiment &ex, const std::vector<ob::PlannerPtr> &planners,
                                                   double maxTime, int runs, const std::string &file)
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
                {
                    ctx->firstSolution =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx->started).count();
                    ctx->firstSolutionCpu = lastmile::threadCpuSeconds() - ctx->startedCpu;
                }
            });
        b.setPreRunEvent(
            [ctx](const ob::PlannerPtr &planner)
            {
                const int index = ctx->runIndex[planner->getName()]++;
                ctx->currentIndex = index;
                const Scenario sc = ctx->source(index);
                *ctx->world = CollisionWorld(sc);
                if (auto curve = std::dynamic_pointer_cast<lastmile::CurveBiRRT>(planner))
                    curve->setSeed(static_cast<unsigned>(index + 1));
                if (auto improving = std::dynamic_pointer_cast<lastmile::bench::ImprovingCurveBiRRT>(planner))
                {
                    improving->setScenario(sc);
                    improving->setSeed(static_cast<unsigned>(index + 1));
                }
                ctx->firstSolution = -1.0;
                ctx->firstSolutionCpu = -1.0;
                ctx->startedCpu = lastmile::threadCpuSeconds();
                ctx->started = std::chrono::steady_clock::now();
            });
        b.setPostRunEvent([ctx](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
                          { addRunMetrics(*ctx, planner, run); });
        ot::Benchmark::Request req(maxTime, 4096.0, static_cast<unsigned>(runs), 0.05, true, false, false);
        b.benchmark(req);
        b.saveResultsToFile(file.c_str());
        return b.getRecordedExperimentData();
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

    /** A CurveBiRRT on \e si with the --param values, named \e name. */
    std::shared_ptr<lastmile::CurveBiRRT> makeCurveBiRRT(const ob::SpaceInformationPtr &si, const Options &opt,
                                                         const std::string &name)
    {
        auto p = std::make_shared<lastmile::CurveBiRRT>(si);
        for (const auto &[param, value] : opt.params)
            if (!p->params().setParam(param, value))
                throw std::invalid_argument("--param " + param + "=" + value +
                                            ": not a CurveBiRRT parameter or a bad value");
        p->setName(name);
        return p;
    }

    /** lastmile's setup for \e sc: its own space, validity checker and motion validator over ctx's world. */
    std::shared_ptr<og::SimpleSetup> makeLastmileSetup(const Scenario &sc, const RunContext &ctx)
    {
        auto ss = lastmile::makeScenarioSetup(sc);
        const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
        si->setStateValidityChecker(std::make_shared<lastmile::FootprintValidityChecker>(si, ctx.world));
        si->setMotionValidator(std::make_shared<lastmile::CurveMotionValidator>(si, ctx.world));
        return ss;
    }

    void runExperiment(const Experiment &ex, const Options &opt)
    {
        const std::string tag =
            opt.outDir + "/" + ex.name + (ex.hasHeading ? "_h" + std::to_string(ex.headingDifferenceDeg) : "");
        const Scenario first = ex.world(0);

        if (opt.hasGroup("lastmile"))
        { // lastmile: CurveBiRRT with GMM and with random sampling
            auto ctx = makeContext(ex, Family::LASTMILE);
            auto ss = makeLastmileSetup(first, *ctx);
            std::vector<ob::PlannerPtr> planners;
            for (const char *mode : {"gmm", "random"})
            {
                auto p = makeCurveBiRRT(ss->getSpaceInformation(), opt, std::string("CurveBiRRT_") + mode);
                p->setSampling(mode);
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

    /** Every run of each planner, pooled over some worlds. */
    using RunPool = std::map<std::string, std::vector<ot::Benchmark::RunProperties>>;

    /**
     * The reversing campaign's summary: pools of runs per row (a world or a set of worlds), printed as
     * a table of medians and the campaign's targets.
     */
    class ReversingSummary
    {
    public:
        explicit ReversingSummary(double budget) : budget_(budget) {}

        /** Rows are printed in the order given here; add() to a row not listed adds it at the end. */
        void addRows(const std::vector<std::string> &rows)
        {
            for (const std::string &row : rows)
                if (rows_.emplace(row, RunPool{}).second)
                    order_.push_back(row);
        }

        void add(const std::string &row, const ot::Benchmark::CompleteExperiment &experiment)
        {
            addRows({row});
            for (const ot::Benchmark::PlannerExperiment &p : experiment.planners)
            {
                // Benchmark names a planner by its type's prefix and its name.
                const std::string prefix = "geometric_";
                const std::string name = p.name.rfind(prefix, 0) == 0 ? p.name.substr(prefix.size()) : p.name;
                if (std::find(planners_.begin(), planners_.end(), name) == planners_.end())
                    planners_.push_back(name);
                auto &runs = rows_[row][name];
                runs.insert(runs.end(), p.runs.begin(), p.runs.end());
            }
        }

        void print(std::ostream &out) const
        {
            out << "| worlds | planner | runs | solved within " << budget_
                << " s (%) | median time to 1st solution (s) | median cusps | median length (m) | median "
                   "curvature jumps | max curvature jumps | paths failing check() |\n"
                   "|---|---|---|---|---|---|---|---|---|---|\n";
            for (const std::string &row : order_)
                for (const std::string &planner : planners_)
                {
                    const auto it = rows_.at(row).find(planner);
                    if (it == rows_.at(row).end())
                        continue;
                    const Figures f = figures(it->second);
                    out << "| " << row << " | " << planner << " | " << f.runs << " | " << format(f.successPercent)
                        << " | " << format(f.medianFirstTime) << " | " << format(f.medianCusps) << " | "
                        << format(f.medianLength) << " | " << format(f.medianJumps) << " | " << format(f.maxJumps)
                        << " | " << f.invalidPaths << " |\n";
                }
        }

        /**
         * The targets on \e row, against the Reeds-Shepp planners of the same run: CurveBiRRT's first
         * solution for success, time and cusps; lastmile's improved path for length; both for curvature jumps.
         */
        void printTargets(std::ostream &out, const std::string &row) const
        {
            const auto pool = rows_.find(row);
            if (pool == rows_.end())
                return;
            const auto get = [&](const std::string &planner)
            {
                const auto it = pool->second.find(planner);
                return it == pool->second.end() ? Figures{} : figures(it->second);
            };
            const Figures curve = get(CURVE_NAME), improved = get(CURVE_IMPROVED_NAME), rs = get(RS_NAME),
                          simplified = get(RS_SIMPLIFY_NAME);
            if (curve.runs == 0 || improved.runs == 0 || rs.runs == 0 || simplified.runs == 0)
                return;
            const auto verdict = [](bool met) { return met ? "**met**" : "**not met**"; };
            out << "- " << row << ": success " << format(curve.successPercent)
                << " % (target >= 99): " << verdict(curve.successPercent >= 99.0) << "\n- " << row
                << ": median time to 1st solution " << format(curve.medianFirstTime) << " s vs " << RS_NAME << " "
                << format(rs.medianFirstTime) << " s: " << verdict(curve.medianFirstTime <= rs.medianFirstTime)
                << "\n- " << row << ": median cusps " << format(curve.medianCusps) << " vs " << format(rs.medianCusps)
                << ": " << verdict(curve.medianCusps <= rs.medianCusps) << "\n- " << row << ": median length "
                << CURVE_IMPROVED_NAME << " " << format(improved.medianLength) << " m vs " << RS_SIMPLIFY_NAME << " "
                << format(simplified.medianLength)
                << " m: " << verdict(improved.medianLength <= simplified.medianLength) << "\n- " << row
                << ": curvature jumps (max over runs) " << format(curve.maxJumps) << ", improved "
                << format(improved.maxJumps) << ": " << verdict(curve.maxJumps == 0.0 && improved.maxJumps == 0.0)
                << "\n";
        }

        static constexpr const char *CURVE_NAME = "CurveBiRRT_reversing";
        static constexpr const char *CURVE_IMPROVED_NAME = "CurveBiRRT_reversing_improved";
        static constexpr const char *RS_NAME = "RRTConnect_ReedsShepp";
        static constexpr const char *RS_SIMPLIFY_NAME = "RRTConnect_ReedsShepp_simplify";
        static constexpr const char *BIT_NAME = "BITstar_ReedsShepp";

    private:
        struct Figures
        {
            int runs{0};
            double successPercent{NAN};
            /** Over all runs, an unsolved one (none within the budget) counting as the budget. */
            double medianFirstTime{NAN};
            double medianCusps{NAN}; ///< this and the rest over solved runs
            double medianLength{NAN};
            double medianJumps{NAN};
            double maxJumps{NAN};
            int invalidPaths{0}; ///< exact solutions whose path fails PathGeometric::check() (not solved)
        };

        static double median(std::vector<double> v)
        {
            if (v.empty())
                return NAN;
            std::sort(v.begin(), v.end());
            const std::size_t n = v.size();
            return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
        }

        /** Three significant digits, "-" for none. */
        static std::string format(double v)
        {
            if (std::isnan(v))
                return "-";
            std::ostringstream out;
            out << std::setprecision(3) << v;
            return out.str();
        }

        Figures figures(const std::vector<ot::Benchmark::RunProperties> &runs) const
        {
            Figures f;
            f.runs = static_cast<int>(runs.size());
            std::vector<double> first, cusps, length, jumps;
            for (const ot::Benchmark::RunProperties &run : runs)
            {
                // Solved: an exact solution whose path passes check(), the first one found within the budget.
                const auto solved = run.find("path length REAL");
                const bool valid = solved != run.end() && run.at("path valid BOOLEAN") == "1";
                if (solved != run.end() && !valid)
                    ++f.invalidPaths;
                const double firstTime = valid ? std::stod(run.at("time to first solution REAL")) : budget_;
                if (!valid || firstTime > budget_)
                {
                    first.push_back(budget_);
                    continue;
                }
                first.push_back(firstTime);
                cusps.push_back(std::stod(run.at("cusps INTEGER")));
                length.push_back(std::stod(solved->second));
                jumps.push_back(std::stod(run.at("curvature jumps INTEGER")));
            }
            if (runs.empty())
                return f;
            f.successPercent = 100.0 * static_cast<double>(length.size()) / static_cast<double>(runs.size());
            f.medianFirstTime = median(first);
            f.medianCusps = median(cusps);
            f.medianLength = median(length);
            f.medianJumps = median(jumps);
            f.maxJumps = jumps.empty() ? NAN : *std::max_element(jumps.begin(), jumps.end());
            return f;
        }

        double budget_;
        std::vector<std::string> order_;
        std::vector<std::string> planners_;
        std::map<std::string, RunPool> rows_;
    };

    /**
     * One world of the reversing campaign: CurveBiRRT with reversing (its first solution) and lastmile's
     * default pipeline (ImprovingCurveBiRRT, improved and post-processed in the same budget); RRTConnect,
     * RRTConnect with simplification in the same budget and BIT* (refining for the whole budget) on Reeds-Shepp.
     */
    std::vector<ot::Benchmark::CompleteExperiment> runReversingExperiment(const Experiment &ex, const Options &opt)
    {
        const std::string tag = opt.outDir + "/" + ex.name;
        const Scenario first = ex.world(0);
        std::vector<ot::Benchmark::CompleteExperiment> recorded;
        if (opt.hasGroup("lastmile"))
        {
            auto ctx = makeContext(ex, Family::LASTMILE);
            auto ss = makeLastmileSetup(first, *ctx);
            auto p = makeCurveBiRRT(ss->getSpaceInformation(), opt, ReversingSummary::CURVE_NAME);
            p->setReverse(first.vehicle.maxReverseSpeed > 0.0);
            auto improved = std::make_shared<lastmile::bench::ImprovingCurveBiRRT>(ss->getSpaceInformation(), opt.time);
            improved->setName(ReversingSummary::CURVE_IMPROVED_NAME);
            recorded.push_back(runBenchmark(*ss, ctx, ex, {p, improved}, opt.time, ex.runs, tag + "_lastmile.log"));
        }
        if (opt.hasGroup("reedsshepp"))
        {
            auto ctx = makeContext(ex, Family::REEDS_SHEPP);
            auto ss = makeSe2Setup(first, *ctx, true);
            const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
            auto rrtConnect = std::make_shared<og::RRTConnect>(si);
            rrtConnect->setName(ReversingSummary::RS_NAME);
            auto simplifying = std::make_shared<lastmile::bench::SimplifyingRRTConnect>(si);
            simplifying->setName(ReversingSummary::RS_SIMPLIFY_NAME);
            auto bitStar = std::make_shared<lastmile::bench::BITstarWithoutProgress>(si);
            bitStar->setName(ReversingSummary::BIT_NAME);
            recorded.push_back(runBenchmark(*ss, ctx, ex, {rrtConnect, simplifying, bitStar}, opt.time, ex.runs,
                                            tag + "_reedsshepp.log"));
        }
        return recorded;
    }

    /** A fixed world run \e runs times (the planners' seeds vary). */
    Experiment fixedWorld(const Scenario &sc, int runs)
    {
        Experiment ex;
        ex.name = sc.name;
        ex.world = [sc](int) { return sc; };
        ex.runs = runs;
        return ex;
    }

    /** The reversing campaign: the shipped reversing scenarios, then the generated parking worlds. */
    void runReversingCampaign(const Options &opt)
    {
        ReversingSummary summary(opt.time);
        const std::string shipped = "shipped (all)", generated = "generated (all)", all = "all";
        std::vector<std::string> rows(std::begin(REVERSING_SCENARIOS), std::end(REVERSING_SCENARIOS));
        rows.push_back(shipped);
        for (int k = 0; k < lastmile::PARKING_KIND_COUNT; ++k)
            rows.push_back(std::string("generated ") + lastmile::toString(static_cast<lastmile::ParkingKind>(k)));
        rows.insert(rows.end(), {generated, all});
        summary.addRows(rows);
        for (const char *name : REVERSING_SCENARIOS)
        {
            if (opt.shippedRuns == 0)
                break;
            const Experiment ex =
                fixedWorld(lastmile::loadScenario(opt.scenarioDir + "/" + name + ".json"), opt.shippedRuns);
            for (const auto &recorded : runReversingExperiment(ex, opt))
                for (const std::string &row : {ex.name, shipped, all})
                    summary.add(row, recorded);
        }
        for (int i = 0; i < opt.parkingWorlds; ++i)
        {
            const std::uint64_t seed = opt.parkingSeed + static_cast<std::uint64_t>(i);
            const std::string kindName = lastmile::toString(lastmile::parkingKindOf(seed));
            if (std::find(opt.parkingKinds.begin(), opt.parkingKinds.end(), kindName) == opt.parkingKinds.end())
                continue;
            const Experiment ex = fixedWorld(lastmile::makeParkingWorld(seed), opt.parkingRuns);
            const std::string kind = "generated " + kindName;
            for (const auto &recorded : runReversingExperiment(ex, opt))
                for (const std::string &row : {kind, generated, all})
                    summary.add(row, recorded);
        }
        std::ostringstream text;
        text << "Parking worlds: seeds " << opt.parkingSeed << "-" << opt.parkingSeed + opt.parkingWorlds - 1 << " x "
             << opt.parkingRuns << " runs; shipped scenarios x " << opt.shippedRuns << " runs; budget " << opt.time
             << " s\n\n";
        summary.print(text);
        text << "\n";
        for (const std::string &row : {shipped, generated, all})
            summary.printTargets(text, row);
        std::cout << text.str();
        std::ofstream(opt.outDir + "/reversing_summary.md") << text.str();
    }

    Options parseOptions(int argc, char **argv)
    {
        Options opt;
        std::vector<std::string> args(argv + 1, argv + argc);
        for (const std::string &a : args)
            if (a == "--reversing")
                opt.reversing = true;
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
                opt.shippedRuns = 1;
                opt.parkingWorlds = 3;
                opt.parkingRuns = 1;
            }
        for (std::size_t i = 0; i < args.size(); ++i)
        {
            const std::string &a = args[i];
            if (a == "--quick" || a == "--reversing")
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
            else if (a == "--shipped-runs")
                opt.shippedRuns = parseCount(a, v, 0);
            else if (a == "--parking-kinds")
            {
                opt.parkingKinds = splitList(v);
                const std::vector<std::string> known = parkingKindNames();
                for (const std::string &k : opt.parkingKinds)
                    if (std::find(known.begin(), known.end(), k) == known.end())
                    {
                        std::string names;
                        for (const std::string &n : known)
                            names += (names.empty() ? "" : ", ") + n;
                        throw std::invalid_argument("--parking-kinds takes " + names + ", got '" + k + "'");
                    }
            }
            else if (a == "--parking-worlds")
                opt.parkingWorlds = parseCount(a, v, 0);
            else if (a == "--parking-runs")
                opt.parkingRuns = parseCount(a, v, 1);
            else if (a == "--parking-seed")
                opt.parkingSeed = static_cast<unsigned>(parseCount(a, v, 0));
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
               "                  [--groups lastmile,reedsshepp,dubins,reference|none] [--param NAME=VALUE ...]\n"
               "       bench_ompl --reversing [--quick] [--out DIR] [--time S] [--seed N] [--scenarios DIR]\n"
               "                  [--shipped-runs N] [--parking-worlds N] [--parking-seed N] [--parking-runs N]\n"
               "                  [--parking-kinds reverse_bay,parallel_gap,dead_end]\n"
               "                  [--groups lastmile,reedsshepp|none] [--param NAME=VALUE ...]\n";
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
        if (opt.reversing)
        {
            runReversingCampaign(opt);
            std::cout << "bench_ompl: logs written to " << opt.outDir << "\n";
            return 0;
        }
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
