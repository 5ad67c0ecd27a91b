// `lastmile simulate`: drive a scenario in closed loop (tracking, 10 Hz re-timing, replanning) and
// write the run folder of docs/formats.md section 3.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include <boost/program_options.hpp>

#include "CommandLine.h"
#include "Commands.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "sim/RunFolder.h"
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
    } // namespace

    int runSimulate(const std::vector<std::string> &args)
    {
        std::string scenarioPath, outDir;
        long long seedArg = -1;
        int runs = 1;
        sim::ClosedLoopConfig config;
        po::options_description desc(
            "lastmile simulate [SCENARIO.json] --out DIR [--seed N] [--runs K]\n\n"
            "Drives the scenario in closed loop: the car sees the moving obstacles only through noisy\n"
            "detections (sensing.rate_hz, position_noise_std), tracks them, re-times its path every\n"
            "0.1 s, replans the path when timing keeps failing and brakes when nothing is safe.\n"
            "Writes DIR/trace.csv, obstacles.csv, metrics.json and run.svg (DIR/run_000/... when\n"
            "K > 1; run k uses seed N + k). Without a scenario: the Cross scenario.\n"
            "Prints one JSON line per run. Exit 0 every run ended without collision (goal reached or\n"
            "stopped); 1 a run collided; 2 bad input (nothing written).\n\n"
            "options");
        desc.add_options()("help,h", "this help")("scenario", po::value(&scenarioPath), "scenario file")(
            "out", po::value(&outDir), "run folder to write (required)")(
            "seed", po::value(&seedArg), "sensing seed (default: the scenario's sensing.seed)")(
            "runs", po::value(&runs)->default_value(1),
            "number of runs")("miss-probability", po::value(&config.missProbability)->default_value(0.0),
                              "robustness: probability of a missed detection")(
            "noise-scale", po::value(&config.noiseScale)->default_value(1.0),
            "robustness: multiplies position_noise_std")("occlusion", po::bool_switch(&config.occlusion),
                                                         "robustness: static obstacles block the sensor's view");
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
        if (vm.count("seed") && seedArg < 0)
        {
            std::fprintf(stderr, "lastmile simulate: --seed must be a non-negative integer\n");
            return EXIT_BAD_INPUT;
        }
        const std::string why = config.validate();
        if (!why.empty())
        {
            std::fprintf(stderr, "lastmile simulate: %s\n", why.c_str());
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
        const std::uint64_t seed0 = vm.count("seed") ? static_cast<std::uint64_t>(seedArg) : scenario.sensing.seed;

        bool anyCollision = false;
        for (int k = 0; k < runs; ++k)
        {
            const sim::SimulationResult r = sim::simulate(scenario, config, seed0 + static_cast<std::uint64_t>(k));
            sim::writeRunFolder(runFolder(outDir, k, runs), scenario, r);
            anyCollision = anyCollision || r.collided;
            std::ostringstream line;
            line << "{\"run\":" << k << ",\"seed\":" << r.seed
                 << ",\"reached_goal\":" << (r.reachedGoal ? "true" : "false")
                 << ",\"collided\":" << (r.collided ? "true" : "false")
                 << ",\"total_time\":" << formatRoundTrip(r.totalTime) << ",\"replans\":" << r.replans
                 << ",\"planning_ms_max\":" << formatRoundTrip(r.planningMsMax) << "}";
            if (runs > 1)
                progress(k + 1, runs);
            std::printf("%s\n", line.str().c_str());
        }
        return anyCollision ? EXIT_NOT_DONE : EXIT_DONE;
    }
} // namespace lastmile::cli
