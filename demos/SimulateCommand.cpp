// `lastmile simulate`: drive a scenario in closed loop (tracking, 10 Hz re-timing, replanning) and
// write the run folder of docs/formats.md section 3.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>

#include <boost/program_options.hpp>

#include "CommandLine.h"
#include "Commands.h"
#include "OutputFormat.h"
#include "PngExport.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"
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

        /** The options of one `lastmile simulate` call. */
        struct SimulateOptions
        {
            std::string scenarioPath, outDir, seedArg;
            int runs{1};
            bool png{false}, verbose{false};
            sim::SimulationConfig config;
            std::optional<std::uint64_t> seed; ///< --seed; else the scenario's sensing.seed
        };

        po::options_description simulateOptionsDescription(SimulateOptions &o)
        {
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
            sim::SimulationConfig &config = o.config;
            desc.add_options()("help,h", "this help")("scenario", po::value(&o.scenarioPath), "scenario file")(
                "out", po::value(&o.outDir), "run folder to write (required)")(
                "seed", po::value(&o.seedArg), "sensing seed (default: the scenario's sensing.seed)")(
                "runs", po::value(&o.runs)->default_value(1),
                "number of runs")("miss-probability", po::value(&config.missProbability)->default_value(0.0),
                                  "robustness: probability of a missed detection")(
                "noise-scale", po::value(&config.noiseScale)->default_value(1.0),
                "robustness: multiplies position_noise_std")("occlusion", po::bool_switch(&config.occlusion),
                                                             "robustness: static obstacles block the sensor's view")(
                "objective", po::value(&config.objective)->default_value("length"),
                "what each path's improvement minimises: length | smooth")(
                "first-solution", po::bool_switch(&config.firstSolution),
                "the paper's behaviour: every path is the planner's first (no improvement, no "
                "shortening)")("png", po::bool_switch(&o.png), "also write PNG pictures (rsvg-convert)");
            addVerboseOption(desc, o.verbose);
            return desc;
        }

        /** Empty when the parsed options are usable, else the message (without the command's name). */
        std::string simulateOptionsProblem(SimulateOptions &o, bool seedGiven)
        {
            char text[160];
            if (o.outDir.empty())
                return "--out is required";
            if (o.runs < 1 || o.runs > 100000)
            {
                std::snprintf(text, sizeof text, "--runs must be in [1, 100000], got %d", o.runs);
                return text;
            }
            std::uint64_t seed = 0;
            if (seedGiven)
            {
                if (const std::string why =
                        parseSeed(o.seedArg, std::numeric_limits<std::uint64_t>::max() - (o.runs - 1), seed);
                    !why.empty())
                    return why + (o.runs > 1 ? ", as run k uses seed N + k" : "");
                o.seed = seed;
            }
            // The robustness options by their command-line names (config.validate() names the fields).
            if (!(o.config.missProbability >= 0.0 && o.config.missProbability < 1.0))
            {
                std::snprintf(text, sizeof text, "--miss-probability must be in [0, 1), got %g",
                              o.config.missProbability);
                return text;
            }
            if (!(o.config.noiseScale >= 0.0) || !std::isfinite(o.config.noiseScale))
            {
                std::snprintf(text, sizeof text, "--noise-scale must be a finite number >= 0, got %g",
                              o.config.noiseScale);
                return text;
            }
            if (!isObjectiveName(o.config.objective))
                return "--objective must be one of " + objectiveNameList() + ", got '" + o.config.objective + "'";
            if (std::string why = o.config.validate(); !why.empty())
                return why;
            if (o.png && viz::findRsvgConvert().empty())
                return viz::rsvgConvertMissingMessage();
            return "";
        }

        /** Parses and checks \e args into \e o; an exit status when the command ends here (help, bad input). */
        std::optional<int> parseSimulateOptions(const std::vector<std::string> &args, SimulateOptions &o)
        {
            const po::options_description desc = simulateOptionsDescription(o);
            po::positional_options_description pos;
            pos.add("scenario", 1);
            po::variables_map vm;
            if (const auto stop =
                    parseCommandLine("simulate", args, desc, pos, vm, [&desc] { std::cout << desc << "\n"; }))
                return stop;
            if (const std::string why = simulateOptionsProblem(o, vm.count("seed") > 0); !why.empty())
            {
                std::fprintf(stderr, "lastmile simulate: %s\n", why.c_str());
                return EXIT_BAD_INPUT;
            }
            return std::nullopt;
        }

        /** The scenario to drive, or the exit status of bad input (the message printed). */
        std::optional<int> loadSimulatedScenario(const SimulateOptions &o, Scenario &scenario)
        {
            const std::string path =
                o.scenarioPath.empty() ? std::string(LASTMILE_DEFAULT_SIM_SCENARIO) : o.scenarioPath;
            try
            {
                scenario = loadScenario(path);
            }
            catch (const ScenarioError &e)
            {
                std::fprintf(stderr, "lastmile simulate: %s\n", e.what());
                return EXIT_BAD_INPUT;
            }
            // The format allows any positive rate, time limit and speed; the simulator has its own limits.
            if (const std::string limit = sim::simulatorLimitProblem(scenario); !limit.empty())
            {
                std::fprintf(stderr, "lastmile simulate: %s: %s\n", path.c_str(), limit.c_str());
                return EXIT_BAD_INPUT;
            }
            return std::nullopt;
        }

        /** Every folder and file the runs will write, checked (and their temporaries made) before the first run. */
        void addSimulateOutputs(OutputSet &outputs, const SimulateOptions &o)
        {
            for (int k = 0; k < o.runs; ++k)
                sim::addRunFolder(outputs, runFolder(o.outDir, k, o.runs), "--out");
            if (o.runs > 1)
            {
                for (const std::string &f : sim::summaryFiles())
                    outputs.add(o.outDir + "/" + f, "--out");
                outputs.add(o.outDir + "/runs.csv", "--out");
            }
        }

        /** One line on standard error for a run that had no first path or collided. */
        void reportRunFailure(int k, const Scenario &scenario, const sim::SimulationResult &r)
        {
            if (!r.planned)
                std::fprintf(stderr, "lastmile simulate: run %d: no first path (%s)%s\n", k, r.initialFailure.c_str(),
                             scenario.start.v > 0.0 ? ": the car braked along its start curvature" : "");
            else if (r.collided)
                std::fprintf(stderr, "lastmile simulate: run %d: collided at t = %g s\n", k, r.collisionTime);
        }

        /** Run \e k's JSON line on standard output. */
        void printRunLine(int k, const sim::SimulationResult &r)
        {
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
            std::printf("%s\n", dumpJson(line).c_str());
        }

        /** The summary files of K > 1 runs. */
        void writeRunSummaries(OutputSet &outputs, const SimulateOptions &o, const Scenario &scenario,
                               const std::string &set, const std::vector<sim::RunRecord> &records, std::uint64_t seed0)
        {
            const std::string title = scenario.name + ": " + std::to_string(o.runs) + " runs, seeds " +
                                      std::to_string(seed0) + ".." + std::to_string(seed0 + o.runs - 1) + " (" + set +
                                      ")";
            sim::writeSummaryFiles(outputs, o.outDir, {sim::summarizeRuns(records)}, title);
            outputs.write(o.outDir + "/runs.csv", sim::runsCsv(records));
        }

        /** The PNGs of every picture, after the SVGs are in place (rsvg-convert reads them). */
        bool writeAllPngs(const SimulateOptions &o)
        {
            bool ok = true;
            for (int k = 0; k < o.runs && ok; ++k)
                ok = writePngs(runFolder(o.outDir, k, o.runs), {"run", "speed", "profile"});
            if (o.runs > 1 && ok)
                ok = writePngs(o.outDir, {"summary"});
            return ok;
        }
    } // namespace

    /** The command itself; runWritingOutputs() turns its OutputErrors into exit status 2. */
    static int simulateCommand(const std::vector<std::string> &args)
    {
        SimulateOptions o;
        if (const auto stop = parseSimulateOptions(args, o))
            return *stop;
        Scenario scenario;
        if (const auto stop = loadSimulatedScenario(o, scenario))
            return *stop;
        const std::uint64_t seed0 = o.seed.value_or(scenario.sensing.seed);
        OutputSet outputs;
        addSimulateOutputs(outputs, o);

        const OmplMessages messages(o.verbose);
        bool anyFailed = false;
        const std::string set = sim::robustnessSetName(o.config);
        std::vector<sim::RunRecord> records;
        for (int k = 0; k < o.runs; ++k)
        {
            const sim::SimulationResult r = sim::simulate(scenario, o.config, seed0 + static_cast<std::uint64_t>(k));
            sim::writeRunFolder(outputs, runFolder(o.outDir, k, o.runs), scenario, r);
            if (o.runs > 1)
                records.push_back(sim::makeRunRecord(scenario.name, set, r));
            anyFailed = anyFailed || r.collided || !r.planned;
            reportRunFailure(k, scenario, r);
            if (o.runs > 1)
                progress(k + 1, o.runs);
            printRunLine(k, r);
        }
        if (o.runs > 1)
            writeRunSummaries(outputs, o, scenario, set, records, seed0);
        outputs.commit();
        if (o.png && !writeAllPngs(o))
            return EXIT_NOT_DONE;
        return anyFailed ? EXIT_NOT_DONE : EXIT_DONE;
    }

    int runSimulate(const std::vector<std::string> &args)
    {
        return runWritingOutputs("simulate", [&args] { return simulateCommand(args); });
    }
} // namespace lastmile::cli
