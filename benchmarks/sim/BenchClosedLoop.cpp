// bench_closed_loop: the closed loop over the shipped dynamic scenarios x many seeds, and
// the robustness sets (missed detections, more noise, occlusion). Reports per scenario and set:
// outcomes, time and length, clearance, planning-cycle times, replans. A plain program (each run is
// seconds long; Google Benchmark's repetition model does not fit): Markdown on stdout, JSON/CSV and
// the box plots (Fig. 9) in --out, progress on stderr. Exit 1 when a run collided (or, with --quick,
// when a run did not reach the goal: the quick runs all must), so that its ctest smoke test fails.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>
#include <time.h>
#include <vector>

#include <boost/program_options.hpp>
#include <ompl/util/Console.h>

#include "PngExport.h"
#include "lastmile/core/CpuTime.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/GeneratedTraffic.h"
#include "lastmile/core/InputLimits.h"
#include "lastmile/core/ScenarioIO.h"
#include "sim/RunFolder.h"
#include "sim/RunSummary.h"
#include "sim/Simulator.h"

#ifndef LASTMILE_DYNAMIC_SCENARIO_DIR
#define LASTMILE_DYNAMIC_SCENARIO_DIR "scenarios/dynamic"
#endif

namespace po = boost::program_options;
using namespace lastmile;

namespace
{
    struct RobustnessSet
    {
        std::string name;
        sim::SimulationConfig config;
        bool robustness{false}; ///< uses --robust-seeds
    };

    /** The sets by name: nominal, miss20, noise3x, occlusion. */
    bool makeSet(const std::string &name, RobustnessSet &set)
    {
        set.name = name;
        set.config = sim::SimulationConfig();
        set.robustness = name != "nominal";
        if (name == "miss20")
            set.config.missProbability = 0.2;
        else if (name == "noise3x")
            set.config.noiseScale = 3.0;
        else if (name == "occlusion")
            set.config.occlusion = true;
        else if (name != "nominal")
            return false;
        return sim::robustnessSetName(set.config) == name;
    }

    std::vector<std::string> splitList(const std::string &list)
    {
        std::vector<std::string> out;
        std::stringstream in(list);
        std::string item;
        while (std::getline(in, item, ','))
            if (!item.empty())
                out.push_back(item);
        return out;
    }

    /** Scenario files of \e dir, the paper's order first (Fig. 9: C O B F W), then the others by name. */
    std::vector<std::string> scenarioFiles(const std::string &dir, const std::vector<std::string> &only)
    {
        const std::vector<std::string> paper{"cross", "overtake", "bypass", "follow", "wait", "blocked", "pedestrian"};
        std::vector<std::string> stems;
        for (const auto &e : std::filesystem::directory_iterator(dir))
            if (e.path().extension() == ".json")
                stems.push_back(e.path().stem().string());
        const auto rank = [&paper](const std::string &s)
        { return static_cast<std::size_t>(std::find(paper.begin(), paper.end(), s) - paper.begin()); };
        std::sort(stems.begin(), stems.end(),
                  [&](const std::string &a, const std::string &b)
                  { return rank(a) != rank(b) ? rank(a) < rank(b) : a < b; });
        std::vector<std::string> files;
        for (const std::string &s : stems)
            if (only.empty() || std::find(only.begin(), only.end(), s) != only.end())
                files.push_back(dir + "/" + s + ".json");
        return files;
    }

    std::string duration(double seconds)
    {
        char buf[32];
        const int s = static_cast<int>(seconds);
        std::snprintf(buf, sizeof buf, "%dh%02dm%02ds", s / 3600, (s / 60) % 60, s % 60);
        return buf;
    }

    std::string formatNumber(double v)
    {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.2f", v);
        return buf;
    }

    struct Job
    {
        std::size_t scenario, set;
        std::uint64_t seed;
    };
} // namespace

int main(int argc, char **argv)
{
    std::string scenarioDir = LASTMILE_DYNAMIC_SCENARIO_DIR, scenarioList, setList = "nominal,miss20,noise3x,occlusion";
    std::string outDir = "closed_loop_bench";
    int seeds = 100, robustSeeds = 20, jobs = 2, traffic = 0;
    long long firstSeed = 1, trafficFirst = 1;
    bool runFolders = false, png = false, quick = false, firstSolution = false, trafficOnly = false;
    bool collisionFolders = false;
    bool frozenFolders = false;
    bool escapeRefuges = false;
    std::string objective = "length";
    double maneuverHorizon = 0.0, standingShare = 0.0, standingUrgent = 0.0, trafficReverseSpeed = 0.0;
    double escapeContactGain = 0.0, pedestrianPassingSpeed = 0.0;
    int standingUrgentReplans = 0;
    po::options_description desc(
        "bench_closed_loop [options]\n\n"
        "Drives every scenario of --scenario-dir in closed loop for --seeds seeds (nominal set) and\n"
        "--robust-seeds seeds per robustness set (miss20: 20 % missed detections, noise3x: 3x the\n"
        "sensing noise, occlusion: static obstacles hide the moving ones). Prints a Markdown table;\n"
        "writes OUT/summary.json, summary.csv, summary.svg (box plots) and runs.csv.\n\n"
        "options");
    desc.add_options()("help,h", "this help")("scenario-dir", po::value(&scenarioDir),
                                              "folder of scenario files (default: the shipped scenarios/dynamic)")(
        "scenarios", po::value(&scenarioList), "comma-separated scenario names (default: all)")(
        "sets", po::value(&setList)->default_value(setList), "comma-separated sets: nominal,miss20,noise3x,occlusion")(
        "seeds", po::value(&seeds)->default_value(seeds), "seeds per scenario, nominal set")(
        "robust-seeds", po::value(&robustSeeds)->default_value(robustSeeds), "seeds per scenario, robustness sets")(
        "first-seed", po::value(&firstSeed)->default_value(firstSeed),
        "first sensing seed")("jobs", po::value(&jobs)->default_value(jobs), "runs in parallel (threads)")(
        "out", po::value(&outDir)->default_value(outDir), "folder for the summary files")(
        "first-solution", po::bool_switch(&firstSolution),
        "every path is the planner's first (the paper's behaviour; default: improved, then shortened)")(
        "objective", po::value(&objective)->default_value(objective), "the improvement's objective: length | smooth")(
        "maneuver-horizon", po::value(&maneuverHorizon),
        "look-ahead of the moving tracks' manoeuvre envelopes, s (0: constant velocity only; default: the loop's)")(
        "standing-share", po::value(&standingShare),
        "most of a core the replans take while the car stands, in (0, 1] (default: the loop's)")(
        "standing-urgent-time", po::value(&standingUrgent),
        "escapes from a track predicted to reach the standing car within this are not held back by "
        "--standing-share, s (0: off; default: the loop's)")(
        "standing-urgent-replans", po::value(&standingUrgentReplans),
        "at most this many such escapes per wait (default: the loop's)")(
        "escape-refuges", po::value(&escapeRefuges),
        "1: every other escape replan pulls aside to a refuge beside the car's way, 0: never (default: the loop's)")(
        "escape-contact-gain", po::value(&escapeContactGain),
        "an escape's first predicted contact with a track's body must come this much later, s, or about as late "
        "with a larger clearance, whether or not the car may reverse (default: the loop's, inf: by clearance "
        "alone)")(
        "pedestrian-passing-speed", po::value(&pedestrianPassingSpeed),
        "the car drives at most this fast, m/s, where it passes a pedestrian track closely (default: the loop's, "
        "inf: no limit)")("run-folders", po::bool_switch(&runFolders),
                          "also write every run's folder (OUT/runs/SET/SCENARIO/seed_N)")(
        "collision-folders", po::bool_switch(&collisionFolders),
        "write the folder of every run that collided, with its scenario.json (OUT/collisions/SET/SCENARIO/seed_N)")(
        "frozen-folders", po::bool_switch(&frozenFolders),
        "write the folder of every run that froze (planned, neither reached the goal nor collided), with its "
        "scenario.json (OUT/frozen/SET/SCENARIO/seed_N)")(
        "traffic", po::value(&traffic)->default_value(traffic),
        "also drive this many generated traffic scenarios (makeTrafficScenario(seed)); one summary row per layout")(
        "traffic-first", po::value(&trafficFirst)->default_value(trafficFirst),
        "generator seed of the first traffic scenario (the held-out slice starts at 1000001)")(
        "traffic-reverse-speed", po::value(&trafficReverseSpeed)->default_value(trafficReverseSpeed),
        "the generated scenarios' vehicle.max_reverse_speed, m/s (0: forward only, as generated)")(
        "traffic-only", po::bool_switch(&trafficOnly), "drive the generated scenarios only, not --scenario-dir's")(
        "png", po::bool_switch(&png), "also render summary.svg to summary.png (rsvg-convert)")(
        "quick", po::bool_switch(&quick),
        "smoke test: pedestrian x 2 seeds, nominal set only (unless --scenarios names others); every run "
        "must reach the goal");
    po::variables_map vm;
    try
    {
        po::store(po::parse_command_line(argc, argv, desc), vm);
        po::notify(vm);
    }
    catch (const po::error &e)
    {
        std::fprintf(stderr, "bench_closed_loop: %s (see --help)\n", e.what());
        return 2;
    }
    if (vm.count("help"))
    {
        std::cout << desc << "\n";
        return 0;
    }
    if (quick)
    {
        if (scenarioList.empty())
            scenarioList = "pedestrian";
        setList = "nominal";
        seeds = 2;
    }
    if (seeds < 1 || robustSeeds < 1 || jobs < 1 || jobs > 64 || firstSeed < 0 || traffic < 0 || trafficFirst < 0 ||
        (trafficOnly && traffic == 0) ||
        !(trafficReverseSpeed == 0.0 || MAX_REVERSE_SPEED_RANGE.contains(trafficReverseSpeed)))
    {
        std::fprintf(stderr, "bench_closed_loop: --seeds and --robust-seeds must be >= 1, --jobs in [1, 64], "
                             "--first-seed, --traffic and --traffic-first >= 0, --traffic-only needs --traffic, "
                             "--traffic-reverse-speed 0 or in [0.1, 50]\n");
        return 2;
    }
    if (png && viz::findRsvgConvert().empty())
    {
        std::fprintf(stderr, "bench_closed_loop: %s\n", viz::rsvgConvertMissingMessage());
        return 2;
    }
    std::vector<RobustnessSet> sets;
    for (const std::string &name : splitList(setList))
    {
        RobustnessSet set;
        if (!makeSet(name, set))
        {
            std::fprintf(stderr, "bench_closed_loop: unknown set '%s' (nominal, miss20, noise3x, occlusion)\n",
                         name.c_str());
            return 2;
        }
        set.config.firstSolution = firstSolution;
        set.config.objective = objective;
        // Given options replace the loop's defaults as they are: validate() names a bad value.
        if (vm.count("maneuver-horizon"))
            set.config.carManeuvers.horizon = set.config.pedestrianManeuvers.horizon = maneuverHorizon;
        if (vm.count("standing-share"))
            set.config.standingReplanShare = standingShare;
        if (vm.count("standing-urgent-time"))
            set.config.standingUrgentTime = standingUrgent;
        if (vm.count("standing-urgent-replans"))
            set.config.standingUrgentReplans = standingUrgentReplans;
        if (vm.count("escape-refuges"))
            set.config.escapeRefuges = escapeRefuges;
        if (vm.count("escape-contact-gain"))
            set.config.escapeContactGain = set.config.reversingEscapeContactGain = escapeContactGain;
        if (vm.count("pedestrian-passing-speed"))
            set.config.pedestrianPassingSpeed = pedestrianPassingSpeed;
        if (const std::string why = set.config.validate(); !why.empty())
        {
            std::fprintf(stderr, "bench_closed_loop: %s\n", why.c_str());
            return 2;
        }
        sets.push_back(set);
    }
    std::vector<Scenario> scenarios;
    std::vector<std::string> groups; // the summary row of each scenario: its name, or a generated one's layout
    if (trafficOnly)
        scenarioDir.clear();
    else if (!std::filesystem::is_directory(scenarioDir))
    {
        std::fprintf(stderr, "bench_closed_loop: --scenario-dir %s is not a folder\n", scenarioDir.c_str());
        return 2;
    }
    const std::vector<std::string> only = splitList(scenarioList);
    try
    {
        if (!scenarioDir.empty())
            for (const std::string &file : scenarioFiles(scenarioDir, only))
            {
                scenarios.push_back(loadScenario(file));
                groups.push_back(scenarios.back().name);
            }
    }
    catch (const ScenarioError &e)
    {
        std::fprintf(stderr, "bench_closed_loop: %s\n", e.what());
        return 2;
    }
    if (!trafficOnly && (scenarios.empty() || (!only.empty() && scenarios.size() != only.size())))
    {
        std::fprintf(stderr, "bench_closed_loop: no scenario file (or not one for each of --scenarios) in %s\n",
                     scenarioDir.c_str());
        return 2;
    }
    for (int k = 0; k < traffic; ++k)
    {
        const TrafficScenario generated = makeTrafficScenario(static_cast<std::uint64_t>(trafficFirst + k));
        scenarios.push_back(generated.scenario);
        scenarios.back().vehicle.maxReverseSpeed = trafficReverseSpeed;
        groups.push_back(std::string("traffic_") + toString(generated.layout));
    }
    std::vector<std::string> groupNames; // in order of first appearance
    for (const std::string &g : groups)
        if (std::find(groupNames.begin(), groupNames.end(), g) == groupNames.end())
            groupNames.push_back(g);

    std::vector<Job> work;
    for (std::size_t k = 0; k < sets.size(); ++k)
        for (std::size_t i = 0; i < scenarios.size(); ++i)
            for (int s = 0; s < (sets[k].robustness ? robustSeeds : seeds); ++s)
                work.push_back({i, k, static_cast<std::uint64_t>(firstSeed + s)});

    // The simulator is thread-safe: no globals but OMPL's seed generator (mutex-protected; every planner
    // is seeded locally) and the curve-table cache (mutex); each run owns its loop and planner. The
    // planner's own errors (a replan whose goal a stopped track covers, say) are part of normal
    // closed-loop operation.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    std::vector<sim::RunRecord> records(work.size());
    std::atomic<std::size_t> next{0};
    std::atomic<int> collided{0}, missedGoal{0};
    std::mutex progressMutex;
    std::size_t done = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&start]
    { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const auto worker = [&]
    {
        for (std::size_t j; (j = next.fetch_add(1)) < work.size();)
        {
            const Job &job = work[j];
            const Scenario &scenario = scenarios[job.scenario];
            const RobustnessSet &set = sets[job.set];
            const auto wall0 = std::chrono::steady_clock::now();
            const double cpu0 = lastmile::threadCpuSeconds();
            const sim::SimulationResult r = sim::simulate(scenario, set.config, job.seed);
            const double cpu = lastmile::threadCpuSeconds() - cpu0;
            const double wallRun = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
            const std::string runName = set.name + "/" + scenario.name + "/seed_" + std::to_string(job.seed);
            if (runFolders)
                sim::writeRunFolder(outDir + "/runs/" + runName, scenario, r);
            const auto keepFolder = [&](const std::string &kind)
            {
                sim::writeRunFolder(outDir + "/" + kind + "/" + runName, scenario, r);
                writeFileAtomically(outDir + "/" + kind + "/" + runName + "/scenario.json",
                                    formatScenarioJson(scenario));
            };
            if (collisionFolders && r.collided)
                keepFolder("collisions");
            if (frozenFolders && r.frozen())
                keepFolder("frozen");
            records[j] = sim::makeRunRecord(groups[job.scenario], set.name, r);
            records[j].wallSeconds = wallRun;
            records[j].cpuSeconds = cpu;
            if (r.collided)
                ++collided;
            if (!r.reachedGoal)
                ++missedGoal;
            std::lock_guard<std::mutex> lock(progressMutex);
            ++done;
            const double t = elapsed();
            std::fprintf(stderr, "\r%zu/%zu runs (%s %s), %d collided, elapsed %s, left ~%s   ", done, work.size(),
                         set.name.c_str(), scenario.name.c_str(), collided.load(), duration(t).c_str(),
                         duration(t / static_cast<double>(done) * static_cast<double>(work.size() - done)).c_str());
            std::fflush(stderr);
        }
    };
    std::vector<std::thread> threads;
    for (int k = 0; k < std::min<int>(jobs, static_cast<int>(work.size())); ++k)
        threads.emplace_back(worker);
    for (std::thread &t : threads)
        t.join();
    const double wall = elapsed();
    // The whole process (workers and the loops' background replans) against the cores asked for.
    const double processCpu = lastmile::cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    const int used = std::min<int>(jobs, static_cast<int>(work.size()));
    const double cpuShareOverall = wall > 0.0 ? processCpu / (wall * used) : 0.0;
    std::fprintf(stderr, "\n");

    // Summaries in set, then scenario order.
    std::vector<sim::RunSetSummary> summaries;
    for (std::size_t k = 0; k < sets.size(); ++k)
        for (const std::string &name : groupNames)
        {
            std::vector<sim::RunRecord> group;
            for (std::size_t j = 0; j < work.size(); ++j)
                if (work[j].set == k && groups[work[j].scenario] == name)
                    group.push_back(records[j]);
            summaries.push_back(sim::summarizeRuns(group));
        }
    std::ostringstream extra;
    extra << "\"first_seed\": " << firstSeed << ", \"seeds\": " << seeds << ", \"robust_seeds\": " << robustSeeds
          << ", \"traffic\": " << traffic << ", \"traffic_first\": " << trafficFirst << ", \"jobs\": " << jobs
          << ", \"runs\": " << work.size() << ", \"wall_time_s\": " << formatRoundTrip(wall)
          << ", \"hardware_threads\": " << std::thread::hardware_concurrency()
          << ", \"process_cpu_s\": " << formatRoundTrip(processCpu)
          << ", \"cpu_share_overall\": " << formatRoundTrip(cpuShareOverall);
    std::ostringstream title;
    title << "Closed loop (Fig. 9), seeds: ";
    for (std::size_t k = 0; k < sets.size(); ++k)
    {
        const int n = sets[k].robustness ? robustSeeds : seeds;
        title << (k ? ", " : "") << sets[k].name << " " << firstSeed << ".." << firstSeed + n - 1;
    }
    sim::writeSummaryFiles(outDir, summaries, title.str(), extra.str());
    writeFileAtomically(outDir + "/runs.csv", sim::runsCsv(records));
    if (png)
    {
        const std::string why = viz::convertSvgToPng(outDir + "/summary.svg", outDir + "/summary.png");
        if (!why.empty())
            std::fprintf(stderr, "bench_closed_loop: %s\n", why.c_str());
    }
    std::cout << sim::summaryMarkdown(summaries) << "\n"
              << work.size() << " runs in " << duration(wall) << " wall time with --jobs " << jobs << " ("
              << std::thread::hardware_concurrency() << " hardware threads), process CPU " << duration(processCpu)
              << " = " << formatNumber(cpuShareOverall) << " of the " << used
              << " cores asked for (CPU share per row: the simulating thread only, without background replans); "
                 "summary in "
              << outDir << "\n";
    if (collided > 0 || (quick && missedGoal > 0))
    {
        std::fprintf(stderr, "bench_closed_loop: %d of %zu runs collided, %d did not reach the goal%s\n",
                     collided.load(), work.size(), missedGoal.load(),
                     quick ? " (--quick: every run must reach it)" : "");
        return 1;
    }
    return 0;
}
