// `lastmile simulate`: drive a scenario in closed loop (tracking, 10 Hz re-timing, replanning) and
// write the run folder of docs/formats.md section 3.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

#include <boost/program_options.hpp>

#include "CommandLine.h"
#include "Commands.h"
#include "OutputFormat.h"
#include "PngExport.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "sim/RunFolder.h"
#include "sim/RunSummary.h"
#include "sim/Simulator.h"

#ifndef LASTMILE_DEFAULT_SIM_SCENARIO
#define LASTMILE_DEFAULT_SIM_SCENARIO "scenarios/dynamic/cross.json"
#endif

namespace po = boost::program_options;

namespace lastmile::cli
{
    namespace
    {
        std::string runFolder(const std::string &out, int run, int runs)
        {
            if (runs == 1)
                return out;
            char name[32];
            std::snprintf(name, sizeof name, "/run_%03d", run);
            return out + name;
        }

        void progress(int done, int total)
        {
            constexpr int WIDTH = 40;
            const int filled = total > 0 ? done * WIDTH / total : WIDTH;
            std::fprintf(stderr, "\r[%s%s] %d/%d", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                         std::string(static_cast<std::size_t>(WIDTH - filled), '.').c_str(), done, total);
            if (done == total)
                std::fprintf(stderr, "\n");
            std::fflush(stderr);
        }

        /** PNG beside each named SVG of \e dir; false (and a message) when a conversion failed. */
        bool writePngs(const std::string &dir, const std::vector<std::string> &names)
        {
            for (const std::string &name : names)
            {
                const std::string why = viz::convertSvgToPng(dir + "/" + name + ".svg", dir + "/" + name + ".png");
                if (!why.empty())
                {
                    std::fprintf(stderr, "lastmile simulate: %s\n", why.c_str());
                    return false;
                }
            }
            return true;
        }
    } // namespace

    /** The command itself; runWritingOutputs() turns its OutputErrors into exit status 2. */
    static int simulateCommand(const std::vector<std::string> &args)
    {
        std::string scenarioPath, outDir, seedArg;
        int runs = 1;
        bool png = false, verbose = false;
        sim::SimulationConfig config;
        po::options_description desc(
            "lastmile simulate [SCENARIO.json] --out DIR [--seed N] [--runs K] [--png]\n\n"
            "Drives the scenario in closed loop: the car sees the moving obstacles only through noisy\n"
            "detections (sensing.rate_hz, position_noise_std), tracks them, re-times its path every\n"
            "0.1 s, replans the path when timing keeps failing and brakes when nothing is safe.\n"
            "Writes DIR/trace.csv, obstacles.csv, metrics.json, cycles.csv and the pictures run.svg\n"
            "(footprints), speed.svg (speed heat map), profile.svg (speed, acceleration); when K > 1\n"
            "DIR/run_000/... (run k uses seed N + k) and DIR/summary.json, summary.csv, summary.svg\n"
            "(box plots of total time and path length). --png also renders every picture to PNG\n"
            "(needs rsvg-convert, Debian package librsvg2-bin). Without a scenario: the Cross scenario.\n"
            "Prints one JSON line per run. Exit 0 every run ended without collision (goal reached or\n"
            "stopped); 1 a run collided or had no first path (JSON \"status\": invalid_start,\n"
            "invalid_goal, timeout, no_safe_timing; a moving car then brakes along its start\n"
            "curvature); 2 bad input or an output that cannot be written (checked before the first\n"
            "run; nothing written; sensing.rate_hz at most 1000). All files replace the old ones\n"
            "together after the last run (docs/cli.md).\n\n"
            "options");
        desc.add_options()("help,h", "this help")("scenario", po::value(&scenarioPath), "scenario file")(
            "out", po::value(&outDir), "run folder to write (required)")(
            "seed", po::value(&seedArg), "sensing seed (default: the scenario's sensing.seed)")(
            "runs", po::value(&runs)->default_value(1),
            "number of runs")("miss-probability", po::value(&config.missProbability)->default_value(0.0),
                              "robustness: probability of a missed detection")(
            "noise-scale", po::value(&config.noiseScale)->default_value(1.0),
            "robustness: multiplies position_noise_std")("occlusion", po::bool_switch(&config.occlusion),
                                                         "robustness: static obstacles block the sensor's view")(
            "shortcut", po::bool_switch(&config.shortcutPaths),
            "shorten every planned path (CurvePathShortcutter) before it is timed")(
            "png", po::bool_switch(&png), "also write PNG pictures (rsvg-convert)");
        addVerboseOption(desc, verbose);
        po::positional_options_description pos;
        pos.add("scenario", 1);
        po::variables_map vm;
        if (const auto stop = parseCommandLine("simulate", args, desc, pos, vm, [&desc] { std::cout << desc << "\n"; }))
            return *stop;
        if (outDir.empty())
        {
            std::fprintf(stderr, "lastmile simulate: --out is required\n");
            return EXIT_BAD_INPUT;
        }
        if (runs < 1 || runs > 100000)
        {
            std::fprintf(stderr, "lastmile simulate: --runs must be in [1, 100000], got %d\n", runs);
            return EXIT_BAD_INPUT;
        }
        std::uint64_t seedValue = 0;
        if (vm.count("seed"))
            if (const std::string why =
                    parseSeed(seedArg, std::numeric_limits<std::uint64_t>::max() - (runs - 1), seedValue);
                !why.empty())
            {
                std::fprintf(stderr, "lastmile simulate: %s%s\n", why.c_str(),
                             runs > 1 ? ", as run k uses seed N + k" : "");
                return EXIT_BAD_INPUT;
            }
        // The robustness options by their command-line names (config.validate() names the fields).
        if (!(config.missProbability >= 0.0 && config.missProbability < 1.0))
        {
            std::fprintf(stderr, "lastmile simulate: --miss-probability must be in [0, 1), got %g\n",
                         config.missProbability);
            return EXIT_BAD_INPUT;
        }
        if (!(config.noiseScale >= 0.0) || !std::isfinite(config.noiseScale))
        {
            std::fprintf(stderr, "lastmile simulate: --noise-scale must be a finite number >= 0, got %g\n",
                         config.noiseScale);
            return EXIT_BAD_INPUT;
        }
        const std::string why = config.validate();
        if (!why.empty())
        {
            std::fprintf(stderr, "lastmile simulate: %s\n", why.c_str());
            return EXIT_BAD_INPUT;
        }
        if (png && viz::findRsvgConvert().empty())
        {
            std::fprintf(stderr, "lastmile simulate: %s\n", viz::rsvgConvertMissingMessage());
            return EXIT_BAD_INPUT;
        }
        Scenario scenario;
        try
        {
            scenario = loadScenario(scenarioPath.empty() ? std::string(LASTMILE_DEFAULT_SIM_SCENARIO) : scenarioPath);
        }
        catch (const ScenarioError &e)
        {
            std::fprintf(stderr, "lastmile simulate: %s\n", e.what());
            return EXIT_BAD_INPUT;
        }
        const std::uint64_t seed0 = vm.count("seed") ? seedValue : scenario.sensing.seed;
        // The format allows any positive rate, time limit and speed; the simulator has its own limits.
        if (const std::string limit = sim::simulatorLimitProblem(scenario); !limit.empty())
        {
            std::fprintf(stderr, "lastmile simulate: %s: %s\n",
                         scenarioPath.empty() ? LASTMILE_DEFAULT_SIM_SCENARIO : scenarioPath.c_str(), limit.c_str());
            return EXIT_BAD_INPUT;
        }
        // Every folder and file the runs will write, checked before the first run (bad output paths
        // write nothing); all replace the old ones together at the end.
        OutputSet outputs;
        for (int k = 0; k < runs; ++k)
            sim::addRunFolder(outputs, runFolder(outDir, k, runs), "--out");
        if (runs > 1)
        {
            for (const std::string &f : sim::summaryFiles())
                outputs.add(outDir + "/" + f, "--out");
            outputs.add(outDir + "/runs.csv", "--out");
        }

        const OmplMessages messages(verbose);
        bool anyCollision = false, anyUnplanned = false;
        const std::string set = sim::robustnessSetName(config);
        std::vector<sim::RunRecord> records;
        for (int k = 0; k < runs; ++k)
        {
            const sim::SimulationResult r = sim::simulate(scenario, config, seed0 + static_cast<std::uint64_t>(k));
            sim::writeRunFolder(outputs, runFolder(outDir, k, runs), scenario, r);
            if (runs > 1)
                records.push_back(sim::makeRunRecord(scenario.name, set, r));
            anyCollision = anyCollision || r.collided;
            if (!r.planned)
            {
                anyUnplanned = true;
                std::fprintf(stderr, "lastmile simulate: run %d: no first path (%s)%s\n", k, r.initialFailure.c_str(),
                             scenario.start.v > 0.0 ? ": the car braked along its start curvature" : "");
            }
            else if (r.collided)
                std::fprintf(stderr, "lastmile simulate: run %d: collided at t = %g s\n", k, r.collisionTime);
            nlohmann::ordered_json line;
            line["run"] = k;
            line["seed"] = r.seed;
            if (!r.planned)
                line["status"] = r.initialFailure;
            line["reached_goal"] = r.reachedGoal;
            line["collided"] = r.collided;
            line["total_time"] = r.totalTime;
            line["replans"] = r.replans;
            line["planning_ms_max"] = r.planningMsMax;
            if (runs > 1)
                progress(k + 1, runs);
            std::printf("%s\n", dumpJson(line).c_str());
        }
        if (runs > 1)
        {
            const std::vector<sim::RunSetSummary> summary{sim::summarizeRuns(records)};
            sim::writeSummaryFiles(outputs, outDir, summary,
                                   scenario.name + ": " + std::to_string(runs) + " runs, seeds " +
                                       std::to_string(seed0) + ".." + std::to_string(seed0 + runs - 1) + " (" + set +
                                       ")");
            outputs.write(outDir + "/runs.csv", sim::runsCsv(records));
        }
        outputs.commit();
        // The PNGs after the SVGs are in place: rsvg-convert reads them.
        bool pngOk = true;
        if (png)
        {
            for (int k = 0; k < runs && pngOk; ++k)
                pngOk = writePngs(runFolder(outDir, k, runs), {"run", "speed", "profile"});
            if (runs > 1 && pngOk)
                pngOk = writePngs(outDir, {"summary"});
        }
        if (!pngOk)
            return EXIT_NOT_DONE;
        return anyCollision || anyUnplanned ? EXIT_NOT_DONE : EXIT_DONE;
    }

    int runSimulate(const std::vector<std::string> &args)
    {
        return runWritingOutputs("simulate", [&args] { return simulateCommand(args); });
    }
} // namespace lastmile::cli
