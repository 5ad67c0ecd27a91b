#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "SampleStatistics.h"
#include "lastmile/core/FileUtil.h"
#include "sim/Simulator.h"

namespace lastmile::sim
{
    /** \brief What a summary keeps of one closed-loop run (a SimulationResult without its trace). */
    struct RunRecord
    {
        std::string scenario; ///< scenario name
        std::string set;      ///< e.g. "nominal", "miss20", "noise3x", "occlusion"
        std::uint64_t seed{0};
        bool planned{false}, reached{false}, collided{false}, stopped{false};
        bool collidedWhileMoving{false}, frozen{false}; ///< SimulationResult's fault accounting
        double totalTime{0.0}, pathLength{0.0}, minClearance{0.0};
        double timeToGoalRatio{0.0}; ///< total time over the obstacle-free minimum (NaN: not reached)
        int replans{0};
        std::vector<double> cycleMs; ///< planning time of every cycle
        double wallSeconds{0.0};     ///< wall time of the simulation (set by the caller; 0: not measured)
        double cpuSeconds{0.0};      ///< CPU time of the simulating thread, background replans not included
        /** SimulationResult's standing accounting: time stood, the loop's CPU and planning budgets in it, s. */
        double standingTime{0.0}, standingCpuSeconds{0.0}, standingBudgetSeconds{0.0};
    };

    /**
     * \brief Name of the robustness set of \e config: "nominal", or its departures from the defaults
     * joined by '+', e.g. "miss20", "noise3x", "occlusion", "miss20+occlusion".
     */
    std::string robustnessSetName(const SimulationConfig &config);

    /** \brief The record of a run. */
    RunRecord makeRunRecord(const std::string &scenario, const std::string &set, const SimulationResult &result);

    /**
     * \brief Runs of one scenario in one set, summarised. "stopped" counts runs that did not reach the
     * goal, did not collide and stood still at the end; "other" the rest (no first path, or moving at
     * the time limit). Collisions are split into those while the car moved (within MOVING_WINDOW_S)
     * and those while it stood; "frozen" counts runs with a first path that neither reached the goal
     * nor collided. Time and length statistics are over the runs that reached the goal; cycle
     * times over all cycles of all runs (nearest-rank percentiles).
     */
    struct RunSetSummary
    {
        std::string scenario, set;
        int runs{0}, reached{0}, stopped{0}, collided{0}, other{0};
        int collidedMoving{0}, collidedStanding{0}, frozen{0};
        double timeRatioMedian{0.0}; ///< total time / obstacle-free minimum, median over the runs that reached the goal
        std::vector<double> totalTimes, pathLengths; ///< of the runs that reached the goal
        double timeMedian{0.0}, timeP90{0.0}, lengthMedian{0.0}, lengthP90{0.0};
        double minClearance{0.0}; ///< smallest over all runs
        double cycleP50{0.0}, cycleP99{0.0}, cycleMax{0.0};
        double worstRunCycleP99{0.0}; ///< the largest per-run p99
        std::uint64_t worstRunSeed{0};
        long cycles{0};
        int replansTotal{0}, replansMax{0};
        /** Sum of CPU over sum of wall time of the runs (NaN when not measured): below 1, the cycle
         * times (wall clock) include waiting for a core. */
        double cpuShare{0.0};
        double standingTime{0.0}; ///< s, summed over the runs
        /** The loop's CPU (measured) and planning budgets (deterministic) while standing over the time
            stood, summed over the runs: the mean share of a core (NaN when no run stood). */
        double standingCpuShare{0.0}, standingBudgetShare{0.0};
        viz::BoxStats timeBox, lengthBox;
    };

    /** \brief Summary of \e records (all of one scenario and set; the first record names them). */
    RunSetSummary summarizeRuns(const std::vector<RunRecord> &records);

    /** \brief The Markdown table: one row per summary. */
    std::string summaryMarkdown(const std::vector<RunSetSummary> &summaries);

    /** \brief CSV with one row per summary (header first); set and scenario quoted per RFC 4180 where needed. */
    std::string summaryCsv(const std::vector<RunSetSummary> &summaries);

    /**
     * \brief JSON: the members of \e extraJsonMembers (JSON object members, e.g. "\"jobs\": 2"), then
     * "summaries": [...]. \throws nlohmann::json::parse_error when \e extraJsonMembers is not such members
     */
    std::string summaryJson(const std::vector<RunSetSummary> &summaries, const std::string &extraJsonMembers = "");

    /** \brief CSV with one row per run: scenario, set, seed, outcome flags, time, length, clearance, replans, cycle
     * p99/max. */
    std::string runsCsv(const std::vector<RunRecord> &records);

    /**
     * \brief The paper's Fig. 9: box plots of total time and path length (runs that reached the goal),
     * one box per scenario, one row of two panels per set, in the order of \e summaries.
     */
    std::string summarySvg(const std::vector<RunSetSummary> &summaries, const std::string &title);

    /** \brief The files writeSummaryFiles() writes: summary.json, summary.csv, summary.svg. */
    const std::vector<std::string> &summaryFiles();

    /** \brief Writes DIR/summary.json, summary.csv and summary.svg (added to \e outputs before) into \e outputs. */
    void writeSummaryFiles(OutputSet &outputs, const std::string &dir, const std::vector<RunSetSummary> &summaries,
                           const std::string &title, const std::string &extraJsonMembers = "");

    /** \brief Writes DIR/summary.json, summary.csv and summary.svg (DIR created), all or nothing. */
    void writeSummaryFiles(const std::string &dir, const std::vector<RunSetSummary> &summaries,
                           const std::string &title, const std::string &extraJsonMembers = "");
} // namespace lastmile::sim
