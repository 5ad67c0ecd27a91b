// Path quality at a fixed budget: lastmile's paths against what an OMPL user would run instead, on
// disk worlds, generated worlds and scenario files, each judged against a per-world reference.
//
//   bench_path_quality [--disk N] [--generated N] [--disk-first SEED] [--generated-first SEED]
//                      [--scenarios DIR|none] [--budget S] [--reference-time S]
//                      [--reference-cache FILE] [--out DIR] [--seed N] [--planners NAME,...]
//                      [--improvement-share X] [--restart-share X] [--route-bias X]
//                      [--guided-searches N]
//
// --disk-first and --generated-first pick the first seed of the disk worlds and of every generated
// kind (default 1), so that a held-out slice of worlds can be judged apart from the one tuned on.
// --planners runs only the named planners (default: all of them; the references are computed anyway).
// --improvement-share and --restart-share split the "lastmile" entry's budget otherwise than
// defaultQualityOptions() does (DEFAULT_IMPROVEMENT_SHARE, DEFAULT_RESTART_SHARE): the improvement
// takes that share of the budget, each of its searches that share of the improvement time.
// --route-bias and --guided-searches set its free-space route guidance (ScenarioPlanningOptions::routeBias,
// guidedSearches; defaults DEFAULT_ROUTE_BIAS, every search; --route-bias 0: none).
//
// Planners, each given --budget s of wall time for planning and smoothing together (their setup is
// outside it): lastmile (defaultQualityOptions() with DEFAULT_IMPROVEMENT_SHARE of the budget for
// the improvement after the first path, by restarted searches, then the shortcut and the optimiser
// in what is left), lastmile first solution
// (improvement_time 0, no shortcut), RRTConnect on ReedsSheppStateSpace followed by
// simplifySolution() in what is left of the budget, ABIT* and AIT* on DubinsStateSpace (path-length
// objective with an unreachable threshold, so they refine for the whole budget). The OMPL planners
// use the three-circle check lastmile uses (Se2FootprintValidityChecker, motions checked every 5 cm).
//
// Reference per world: the shortest of ABIT* (Dubins) run --reference-time s, CurveBiRRT anytime run
// --reference-time s then shortcut for a quarter of that, and the lattice search (latticeSearch(),
// --reference-time s), of those that pass the dense check. References are kept in
// --reference-cache, one row per world name and reference time, and computed only when missing
// (delete the file after changing a world).
//
// Every path is sampled every 5 cm and judged by firstFootprintViolation() (exact car rectangle
// against the static obstacles and the bounds, start and goal), never by the planners' validators.
// Writes DIR/path_quality.csv (one row per world and planner) and DIR/path_quality.md (the summary).
// Exit status: 0 done, 1 a world or file could not be used, 2 a usage error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"

#include "../ompl/BenchArgs.h"
#include "../ompl/PathMetrics.h"
#include "../ompl/Se2Setup.h"
#include "../planner/LatticeSearch.h"
#include "Isolated.h"
#include "QualityMetrics.h"
#include "QualityWorlds.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    using lastmile::Scenario;
    using lastmile::bench::PathSample;

    /** Spacing of the samples every path is judged and measured on, m. */
    constexpr double SAMPLE_SPACING = 0.05;

    /** The "lastmile" entry's split of the budget (--improvement-share, --restart-share). */
    struct PipelineSplit
    {
        double improvementShare{lastmile::DEFAULT_IMPROVEMENT_SHARE};
        double restartShare{lastmile::DEFAULT_RESTART_SHARE};
        double routeBias{lastmile::DEFAULT_ROUTE_BIAS};
        unsigned int guidedSearches{lastmile::EVERY_SEARCH};
    };

    struct Options
    {
        lastmile::bench::WorldSelection worlds{20, 5, LASTMILE_SCENARIO_DIR};
        double budget{0.1};
        double referenceTime{10.0};
        std::string referenceCache;
        std::string outDir{"path_quality"};
        unsigned int seed{42};
        std::vector<std::string> planners; ///< the planners to run by name (empty: all)
        PipelineSplit split;
    };

    /** A planner's answer: solved or not, the wall time it took, and its path sampled every 5 cm. */
    struct PlannedPath
    {
        bool solved{false};
        double seconds{0.0};
        std::vector<PathSample> samples;
        std::string crash; ///< how the isolated run ended when it did not end normally ("" otherwise)
    };

    /** \e p as bytes (solved, seconds, then x, y, theta, kappa, direction, s per sample). */
    std::string serialize(const PlannedPath &p)
    {
        std::vector<double> v{p.solved ? 1.0 : 0.0, p.seconds};
        for (const PathSample &q : p.samples)
            v.insert(v.end(), {q.pose.x, q.pose.y, q.pose.theta, q.kappa, static_cast<double>(q.direction), q.s});
        return std::string(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(double));
    }

    PlannedPath deserialize(const std::string &bytes)
    {
        std::vector<double> v(bytes.size() / sizeof(double));
        std::memcpy(v.data(), bytes.data(), v.size() * sizeof(double));
        PlannedPath p;
        if (v.size() < 2 || (v.size() - 2) % 6 != 0)
        {
            p.crash = "a truncated answer";
            return p;
        }
        p.solved = v[0] != 0.0;
        p.seconds = v[1];
        for (std::size_t i = 2; i + 5 < v.size(); i += 6)
            p.samples.push_back({{v[i], v[i + 1], v[i + 2]}, v[i + 3], static_cast<int>(v[i + 4]), v[i + 5]});
        return p;
    }

    /** \e plan run in a child process (see runIsolated()); a crash is an unsolved run that says so. */
    PlannedPath isolated(const std::function<PlannedPath()> &plan)
    {
        // Each child draws its planners' seeds from OMPL's global seed sequence where the parent left it:
        // advance it here so that every child gets its own.
        const ompl::RNG advance;
        (void)advance;
        std::string bytes, why;
        if (!lastmile::bench::runIsolated([&] { return serialize(plan()); }, bytes, why))
        {
            PlannedPath p;
            p.crash = why;
            return p;
        }
        return deserialize(bytes);
    }

    double secondsSince(std::chrono::steady_clock::time_point start)
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    PlannedPath lastmilePath(const Scenario &sc, double budget, const lastmile::ScenarioPlanningOptions &options)
    {
        const lastmile::ScenarioPlan plan = lastmile::planScenario(sc, budget, options);
        PlannedPath out;
        out.seconds = (plan.solveMs + plan.shortcutMs + plan.optimizeMs) / 1000.0;
        out.solved = plan.solved();
        if (out.solved)
            out.samples = lastmile::bench::sampleCurvePath(plan.segments, SAMPLE_SPACING);
        return out;
    }

    /** The paper's first solution, without improvement or shortcut (the "lastmile" entry is
        defaultQualityOptions(), see pipelineOptions()). */
    lastmile::ScenarioPlanningOptions firstSolutionOptions()
    {
        lastmile::ScenarioPlanningOptions options;
        options.improvementTime = 0.0;
        options.shortcut = false;
        return options;
    }

    enum class Se2Family
    {
        Dubins,
        ReedsShepp
    };

    /** An OMPL planner on the scenario's car as a Dubins or Reeds-Shepp space, timed from its solve(). */
    PlannedPath se2PathInProcess(const Scenario &sc, Se2Family family, double budget, bool simplify,
                                 const std::function<ob::PlannerPtr(const ob::SpaceInformationPtr &)> &makePlanner)
    {
        const double rho = 1.0 / sc.vehicle.maxCurvature;
        const auto world = std::make_shared<lastmile::CollisionWorld>(sc);
        std::shared_ptr<ob::StateSpace> space;
        if (family == Se2Family::Dubins)
            space = std::make_shared<ob::DubinsStateSpace>(rho);
        else
            space = std::make_shared<ob::ReedsSheppStateSpace>(rho);
        const auto ss = lastmile::bench::makeSe2Setup(sc, space, world, SAMPLE_SPACING, !simplify);
        ss->setPlanner(makePlanner(ss->getSpaceInformation()));
        ss->setup();
        PlannedPath out;
        const auto start = std::chrono::steady_clock::now();
        ss->solve(ob::timedPlannerTerminationCondition(budget));
        out.solved = ss->haveExactSolutionPath();
        if (out.solved && simplify)
        {
            const double left = budget - secondsSince(start);
            if (left > 0.0)
                ss->simplifySolution(ob::timedPlannerTerminationCondition(left));
        }
        out.seconds = secondsSince(start);
        if (!out.solved)
            return out;
        const og::PathGeometric &path = ss->getSolutionPath();
        out.samples =
            family == Se2Family::Dubins
                ? lastmile::bench::sampleDubinsPath(*space->as<ob::DubinsStateSpace>(), rho, path, SAMPLE_SPACING)
                : lastmile::bench::sampleReedsSheppPath(*space->as<ob::ReedsSheppStateSpace>(), rho, path,
                                                        SAMPLE_SPACING);
        return out;
    }

    /** se2PathInProcess() in a child process. */
    PlannedPath se2Path(const Scenario &sc, Se2Family family, double budget, bool simplify,
                        const std::function<ob::PlannerPtr(const ob::SpaceInformationPtr &)> &makePlanner)
    {
        return isolated([&] { return se2PathInProcess(sc, family, budget, simplify, makePlanner); });
    }

    ob::PlannerPtr makeAbit(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<og::ABITstar>(si);
    }

    ob::PlannerPtr makeAit(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<og::AITstar>(si);
    }

    ob::PlannerPtr makeRrtConnect(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<og::RRTConnect>(si);
    }

    /** A compared planner: its name and how it plans a world in a budget. */
    struct ComparedPlanner
    {
        std::string name;
        std::function<PlannedPath(const Scenario &, double)> plan;
    };

    /** defaultQualityOptions() for a budget of \e t s, split as \e split says. */
    lastmile::ScenarioPlanningOptions pipelineOptions(double t, const PipelineSplit &split)
    {
        lastmile::ScenarioPlanningOptions options = lastmile::defaultQualityOptions(split.improvementShare * t);
        options.restartShare = split.restartShare;
        options.routeBias = split.routeBias;
        options.guidedSearches = split.guidedSearches;
        return options;
    }

    std::vector<ComparedPlanner> comparedPlanners(const PipelineSplit &split = PipelineSplit())
    {
        return {
            {"lastmile",
             [split](const Scenario &sc, double t) { return lastmilePath(sc, t, pipelineOptions(t, split)); }},
            {"lastmile_first_solution",
             [](const Scenario &sc, double t) { return lastmilePath(sc, t, firstSolutionOptions()); }},
            {"RRTConnect_ReedsShepp_simplified",
             [](const Scenario &sc, double t) { return se2Path(sc, Se2Family::ReedsShepp, t, true, makeRrtConnect); }},
            {"ABITstar_Dubins",
             [](const Scenario &sc, double t) { return se2Path(sc, Se2Family::Dubins, t, false, makeAbit); }},
            {"AITstar_Dubins",
             [](const Scenario &sc, double t) { return se2Path(sc, Se2Family::Dubins, t, false, makeAit); }},
        };
    }

    /** The planners named in \e names, in comparedPlanners()' order (all of them for no name).
        \throws std::invalid_argument for a name that is not one of them */
    std::vector<ComparedPlanner> selectedPlanners(const std::vector<std::string> &names,
                                                  const PipelineSplit &split = PipelineSplit())
    {
        std::vector<ComparedPlanner> all = comparedPlanners(split);
        for (const std::string &name : names)
            if (std::none_of(all.begin(), all.end(), [&](const ComparedPlanner &p) { return p.name == name; }))
                throw std::invalid_argument("--planners: unknown planner '" + name + "'");
        if (names.empty())
            return all;
        std::vector<ComparedPlanner> chosen;
        for (ComparedPlanner &p : all)
            if (std::find(names.begin(), names.end(), p.name) != names.end())
                chosen.push_back(std::move(p));
        return chosen;
    }

    /** The per-world reference: the shortest valid path of the three long searches. */
    struct Reference
    {
        double length{std::numeric_limits<double>::quiet_NaN()};
        std::string source{"none"};
        double abitLength{std::numeric_limits<double>::quiet_NaN()};
        double curveBiRrtLength{std::numeric_limits<double>::quiet_NaN()};
        double latticeLength{std::numeric_limits<double>::quiet_NaN()};
    };

    /** Length of \e path when it is solved and passes the dense check, else NaN. */
    double validLength(const Scenario &sc, const PlannedPath &path)
    {
        if (!path.solved || path.samples.empty() || !lastmile::bench::firstFootprintViolation(sc, path.samples).empty())
            return std::numeric_limits<double>::quiet_NaN();
        return path.samples.back().s - path.samples.front().s;
    }

    Reference computeReference(const Scenario &sc, double time)
    {
        Reference ref;
        ref.abitLength = validLength(sc, se2Path(sc, Se2Family::Dubins, time, false, makeAbit));
        lastmile::ScenarioPlanningOptions anytime;
        anytime.improvementTime = time;
        anytime.shortcut = true;
        anytime.shortcutTimeLimit = 0.25 * time;
        ref.curveBiRrtLength = validLength(sc, lastmilePath(sc, time, anytime));
        lastmile::bench::LatticeSearchOptions latticeOptions;
        latticeOptions.timeLimit = time;
        const lastmile::bench::LatticeSearchResult lattice = lastmile::bench::latticeSearch(sc, latticeOptions);
        if (lattice.status == "found" && lattice.validation == "ok")
        {
            PlannedPath p;
            p.solved = true;
            p.samples = lastmile::bench::sampleCurvePath(lattice.path, SAMPLE_SPACING);
            ref.latticeLength = validLength(sc, p);
        }
        for (const auto &[length, source] :
             {std::pair{ref.abitLength, "ABITstar_Dubins"}, std::pair{ref.curveBiRrtLength, "CurveBiRRT_anytime"},
              std::pair{ref.latticeLength, "lattice"}})
            if (std::isfinite(length) && !(length >= ref.length))
            {
                ref.length = length;
                ref.source = source;
            }
        return ref;
    }

    /** The reference cache: "world,reference_time,reference_length,source,abitstar,curvebirrt,lattice". */
    class ReferenceCache
    {
    public:
        explicit ReferenceCache(std::string file) : file_(std::move(file)) { load(); }

        const Reference *find(const std::string &world, double time) const
        {
            const auto it = rows_.find(key(world, time));
            return it == rows_.end() ? nullptr : &it->second;
        }

        /** Adds a row and rewrites the file (through a temporary file, so it is never half written). */
        void store(const std::string &world, double time, const Reference &ref)
        {
            rows_[key(world, time)] = ref;
            const std::string tmp = file_ + ".tmp";
            {
                std::ofstream out(tmp);
                out.precision(9);
                out << HEADER << "\n";
                for (const auto &[k, r] : rows_)
                    out << k << ',' << r.length << ',' << r.source << ',' << r.abitLength << ',' << r.curveBiRrtLength
                        << ',' << r.latticeLength << '\n';
                if (!out)
                    throw std::runtime_error(tmp + ": cannot write the reference cache");
            }
            std::filesystem::rename(tmp, file_);
        }

    private:
        static constexpr const char *HEADER =
            "world,reference_time,reference_length,source,abitstar_length,curvebirrt_length,lattice_length";

        static std::string key(const std::string &world, double time)
        {
            std::ostringstream k;
            k << world << ',' << time;
            return k.str();
        }

        void load()
        {
            std::ifstream in(file_);
            if (!in)
                return; // no cache yet
            std::string line;
            std::getline(in, line);
            if (line != HEADER)
                throw std::runtime_error(file_ + ": line 1: not a reference cache (expected '" + std::string(HEADER) +
                                         "')");
            for (int lineNo = 2; std::getline(in, line); ++lineNo)
            {
                if (line.empty())
                    continue;
                const std::vector<std::string> f = lastmile::bench::splitList(line);
                if (f.size() != 7)
                    throw std::runtime_error(file_ + ": line " + std::to_string(lineNo) + ": expected 7 fields");
                Reference r;
                try
                {
                    r.length = std::stod(f[2]);
                    r.source = f[3];
                    r.abitLength = std::stod(f[4]);
                    r.curveBiRrtLength = std::stod(f[5]);
                    r.latticeLength = std::stod(f[6]);
                }
                catch (const std::exception &)
                {
                    throw std::runtime_error(file_ + ": line " + std::to_string(lineNo) + ": a length is not a number");
                }
                rows_[f[0] + ',' + f[1]] = r;
            }
        }

        std::string file_;
        std::map<std::string, Reference> rows_;
    };

    /** One planner on one world, measured. */
    struct RunRow
    {
        std::string world;
        std::string kind;
        std::string planner;
        bool solved{false};
        std::string violation; ///< the dense check's first failure ("" when valid)
        std::string crash;     ///< how the planner's isolated run ended, when not normally
        double seconds{0.0};
        double length{0.0};
        double referenceLength{0.0};
        double wigglesPer100m{0.0};
        int curvatureJumps{0};
        double maxCurvatureRate{0.0};
        double maxCurvature{0.0};
        int cusps{0};
        double minClearance{0.0};

        bool valid() const { return solved && violation.empty(); }
        double ratio() const { return length / referenceLength; }
    };

    RunRow measureRun(const lastmile::bench::QualityWorld &w, const std::string &planner, const PlannedPath &p,
                      const lastmile::CollisionWorld &world, double referenceLength)
    {
        RunRow row;
        row.world = w.scenario.name;
        row.kind = w.kind;
        row.planner = planner;
        row.solved = p.solved && !p.samples.empty();
        row.seconds = p.seconds;
        row.crash = p.crash;
        row.referenceLength = referenceLength;
        if (!row.solved)
            return row;
        row.violation = lastmile::bench::firstFootprintViolation(w.scenario, p.samples);
        const lastmile::bench::PathMetrics m = lastmile::bench::measurePath(p.samples, world);
        row.length = m.length;
        row.maxCurvature = m.maxCurvature;
        row.cusps = m.cusps;
        row.minClearance = m.minClearance;
        row.wigglesPer100m = lastmile::bench::wigglesPer100m(p.samples);
        row.curvatureJumps = lastmile::bench::curvatureJumps(p.samples);
        row.maxCurvatureRate = lastmile::bench::maxCurvatureRate(p.samples);
        return row;
    }

    void writeCsv(const std::string &file, const std::vector<RunRow> &rows)
    {
        std::ofstream out(file);
        out.precision(9);
        out << "world,kind,planner,solved,valid,violation,crash,seconds,length,reference_length,length_ratio,"
               "wiggles_per_100m,curvature_jumps,max_curvature_rate,max_curvature,cusps,min_clearance\n";
        for (const RunRow &r : rows)
        {
            out << r.world << ',' << r.kind << ',' << r.planner << ',' << r.solved << ',' << r.valid() << ",\""
                << r.violation << "\",\"" << r.crash << "\"," << r.seconds << ',';
            if (r.solved)
                out << r.length << ',' << r.referenceLength << ',' << r.ratio() << ',' << r.wigglesPer100m << ','
                    << r.curvatureJumps << ',' << r.maxCurvatureRate << ',' << r.maxCurvature << ',' << r.cusps << ','
                    << r.minClearance << '\n';
            else
                out << ',' << r.referenceLength << ",,,,,,,\n";
        }
        if (!out)
            throw std::runtime_error(file + ": cannot write");
    }

    /** The nearest-rank \e q quantile of \e v (NaN for none). */
    double quantile(std::vector<double> v, double q)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
        return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
    }

    std::string fixed(double v, int digits)
    {
        if (std::isnan(v))
            return "-";
        if (std::isinf(v))
            return "inf";
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*f", digits, v);
        return buf;
    }

    /** One summary line per planner over \e rows (in the planners' order). */
    std::string summaryTable(const std::vector<RunRow> &rows, const std::vector<ComparedPlanner> &planners)
    {
        std::ostringstream md;
        md << "| planner | solved (valid) | invalid | crashed | with reverse | length / reference, median | p95 | "
              "wiggles per 100 m, median | curvature jumps, median | max curvature rate, 1/m^2 | time, median s |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const ComparedPlanner &p : planners)
        {
            int worlds = 0, valid = 0, invalid = 0, crashed = 0, reverse = 0;
            std::vector<double> ratios, wiggles, jumps, times;
            double maxRate = 0.0;
            for (const RunRow &r : rows)
            {
                if (r.planner != p.name)
                    continue;
                ++worlds;
                times.push_back(r.seconds);
                crashed += r.crash.empty() ? 0 : 1;
                if (!r.solved)
                    continue;
                if (!r.valid())
                {
                    ++invalid;
                    continue;
                }
                ++valid;
                reverse += r.cusps > 0 ? 1 : 0;
                if (std::isfinite(r.referenceLength))
                    ratios.push_back(r.ratio());
                wiggles.push_back(r.wigglesPer100m);
                jumps.push_back(r.curvatureJumps);
                maxRate = std::max(maxRate, r.maxCurvatureRate);
            }
            md << "| " << p.name << " | " << valid << " / " << worlds << " | " << invalid << " | " << crashed << " | "
               << reverse << " | " << fixed(quantile(ratios, 0.5), 3) << " | " << fixed(quantile(ratios, 0.95), 3)
               << " | " << fixed(quantile(wiggles, 0.5), 2) << " | " << fixed(quantile(jumps, 0.5), 0) << " | "
               << (valid > 0 ? fixed(maxRate, 3) : "-") << " | " << fixed(quantile(times, 0.5), 3) << " |\n";
        }
        return md.str();
    }

    /** Per world kind and planner: valid paths of runs, and the median length ratio to the reference. */
    std::string kindTable(const std::vector<RunRow> &rows, const std::vector<ComparedPlanner> &planners)
    {
        std::vector<std::string> kinds;
        for (const RunRow &r : rows)
            if (std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end())
                kinds.push_back(r.kind);
        std::ostringstream md;
        md << "| world kind |";
        for (const ComparedPlanner &p : planners)
            md << ' ' << p.name << " |";
        md << "\n|---|";
        for (std::size_t i = 0; i < planners.size(); ++i)
            md << "---|";
        md << '\n';
        for (const std::string &kind : kinds)
        {
            md << "| " << kind << " |";
            for (const ComparedPlanner &p : planners)
            {
                int runs = 0, valid = 0;
                std::vector<double> ratios;
                for (const RunRow &r : rows)
                    if (r.kind == kind && r.planner == p.name)
                    {
                        ++runs;
                        valid += r.valid() ? 1 : 0;
                        if (r.valid() && std::isfinite(r.referenceLength))
                            ratios.push_back(r.ratio());
                    }
                md << ' ' << valid << '/' << runs << ", " << fixed(quantile(ratios, 0.5), 3) << " |";
            }
            md << '\n';
        }
        return md.str();
    }

    /** A share in [0, 1). \throws std::invalid_argument otherwise */
    double parseShare(const std::string &flag, const std::string &value)
    {
        const double v = lastmile::bench::parseNumber(flag, value);
        if (!(v >= 0.0 && v < 1.0))
            throw std::invalid_argument(flag + " needs a number in [0, 1), got '" + value + "'");
        return v;
    }

    Options parseOptions(int argc, char **argv)
    {
        using lastmile::bench::parseCount;
        using lastmile::bench::parsePositive;
        Options opt;
        lastmile::bench::parseFlags(argc, argv,
                                    [&opt](const std::string &a, const std::string &v)
                                    {
                                        if (a == "--budget")
                                            opt.budget = parsePositive(a, v);
                                        else if (a == "--reference-time")
                                            opt.referenceTime = parsePositive(a, v);
                                        else if (a == "--reference-cache")
                                            opt.referenceCache = v;
                                        else if (a == "--out")
                                            opt.outDir = v;
                                        else if (a == "--seed")
                                            opt.seed = static_cast<unsigned>(parseCount(a, v, 1));
                                        else if (a == "--improvement-share")
                                            opt.split.improvementShare = parseShare(a, v);
                                        else if (a == "--restart-share")
                                            opt.split.restartShare = parseShare(a, v);
                                        else if (a == "--route-bias")
                                            opt.split.routeBias = parseShare(a, v);
                                        else if (a == "--guided-searches")
                                            opt.split.guidedSearches = static_cast<unsigned>(parseCount(a, v, 0));
                                        else if (a == "--planners")
                                        {
                                            opt.planners = lastmile::bench::splitList(v);
                                            (void)selectedPlanners(opt.planners); // a usage error when unknown
                                        }
                                        else
                                            return lastmile::bench::applyWorldFlag(opt.worlds, a, v);
                                        return true;
                                    });
        if (opt.referenceCache.empty())
            opt.referenceCache = opt.outDir + "/reference_cache.csv";
        return opt;
    }

    int run(const Options &opt)
    {
        const std::vector<lastmile::bench::QualityWorld> worlds = lastmile::bench::qualityWorlds(opt.worlds);
        std::filesystem::create_directories(opt.outDir);
        ReferenceCache cache(opt.referenceCache);
        const std::vector<ComparedPlanner> planners = selectedPlanners(opt.planners, opt.split);
        std::vector<RunRow> rows;
        for (const lastmile::bench::QualityWorld &w : worlds)
        {
            const Scenario &sc = w.scenario;
            const Reference *cached = cache.find(sc.name, opt.referenceTime);
            const Reference ref = cached != nullptr ? *cached : computeReference(sc, opt.referenceTime);
            if (cached == nullptr)
                cache.store(sc.name, opt.referenceTime, ref);
            const lastmile::CollisionWorld world(sc);
            std::cout << sc.name << ": reference " << fixed(ref.length, 2) << " m (" << ref.source << ")";
            for (const ComparedPlanner &p : planners)
            {
                rows.push_back(measureRun(w, p.name, p.plan(sc, opt.budget), world, ref.length));
                const RunRow &r = rows.back();
                std::cout << ", " << p.name << " "
                          << (r.valid()         ? fixed(r.length, 2)
                              : r.solved        ? "INVALID"
                              : r.crash.empty() ? "-"
                                                : "CRASHED");
            }
            std::cout << std::endl;
        }
        writeCsv(opt.outDir + "/path_quality.csv", rows);
        std::ofstream md(opt.outDir + "/path_quality.md");
        md << summaryTable(rows, planners) << "\nValid paths / worlds and the median length ratio, per world kind:\n\n"
           << kindTable(rows, planners);
        if (!md)
            throw std::runtime_error(opt.outDir + "/path_quality.md: cannot write");
        std::cout << "\n" << summaryTable(rows, planners) << "\n" << kindTable(rows, planners);
        return 0;
    }
} // namespace

int main(int argc, char **argv)
{
    Options opt;
    return lastmile::bench::benchMain(
        "bench_path_quality",
        "usage: bench_path_quality [--disk N] [--generated N] [--disk-first SEED] [--generated-first SEED]\n"
        "                          [--scenarios DIR|none] [--budget S] [--reference-time S]\n"
        "                          [--reference-cache FILE] [--out DIR] [--seed N] [--planners NAME,...]\n"
        "                          [--improvement-share X] [--restart-share X] [--route-bias X]\n"
        "                          [--guided-searches N]\n",
        [&] { opt = parseOptions(argc, argv); },
        [&]
        {
            ompl::RNG::setSeed(opt.seed);
            ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
            return run(opt);
        });
}
