#include "sim/RunSummary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "BoxPlotSvg.h"
#include "OutputFormat.h"
#include "PlotPanel.h"
#include "lastmile/core/FileUtil.h"
#include "sim/RunFolder.h"

namespace lastmile::sim
{
    namespace
    {
        /** Fixed-point for the table; "-" when undefined (no run reached the goal). */
        std::string cell(double v, int decimals)
        {
            if (!std::isfinite(v))
                return "-";
            char buf[48];
            std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
            return buf;
        }

        nlohmann::ordered_json boxJson(const viz::BoxStats &b)
        {
            nlohmann::ordered_json j;
            j["n"] = b.n;
            if (b.n > 0)
            {
                j["min"] = jsonNumber(b.min);
                j["q1"] = jsonNumber(b.q1);
                j["median"] = jsonNumber(b.median);
                j["q3"] = jsonNumber(b.q3);
                j["max"] = jsonNumber(b.max);
                j["whisker_low"] = jsonNumber(b.whiskerLow);
                j["whisker_high"] = jsonNumber(b.whiskerHigh);
                j["outliers"] = nlohmann::ordered_json::array();
                for (double v : b.outliers)
                    j["outliers"].push_back(jsonNumber(v));
            }
            return j;
        }

        nlohmann::ordered_json summaryObject(const RunSetSummary &s)
        {
            nlohmann::ordered_json j;
            j["set"] = s.set;
            j["scenario"] = s.scenario;
            j["runs"] = s.runs;
            j["reached"] = s.reached;
            j["stopped"] = s.stopped;
            j["collided"] = s.collided;
            j["other"] = s.other;
            j["collided_moving"] = s.collidedMoving;
            j["collided_standing"] = s.collidedStanding;
            j["frozen"] = s.frozen;
            j["time_to_goal_ratio_median"] = jsonNumber(s.timeRatioMedian);
            j["total_time_median"] = jsonNumber(s.timeMedian);
            j["total_time_p90"] = jsonNumber(s.timeP90);
            j["path_length_median"] = jsonNumber(s.lengthMedian);
            j["path_length_p90"] = jsonNumber(s.lengthP90);
            j["min_clearance"] = jsonNumber(s.minClearance);
            j["cycles"] = s.cycles;
            j["cycle_ms_p50"] = jsonNumber(s.cycleP50);
            j["cycle_ms_p99"] = jsonNumber(s.cycleP99);
            j["cycle_ms_max"] = jsonNumber(s.cycleMax);
            j["worst_run_cycle_ms_p99"] = jsonNumber(s.worstRunCycleP99);
            j["worst_run_seed"] = s.worstRunSeed;
            j["replans_total"] = s.replansTotal;
            j["replans_max"] = s.replansMax;
            j["cpu_share"] = jsonNumber(s.cpuShare);
            j["standing_s"] = jsonNumber(s.standingTime);
            j["standing_cpu_share"] = jsonNumber(s.standingCpuShare);
            j["standing_budget_share"] = jsonNumber(s.standingBudgetShare);
            j["total_time_box"] = boxJson(s.timeBox);
            j["path_length_box"] = boxJson(s.lengthBox);
            return j;
        }

        double percent(int part, int whole)
        {
            return whole > 0 ? 100.0 * part / whole : 0.0;
        }
    } // namespace

    std::string robustnessSetName(const SimulationConfig &config)
    {
        const SimulationConfig defaults;
        std::string name;
        const auto add = [&name](const std::string &part) { name += (name.empty() ? "" : "+") + part; };
        if (config.missProbability != defaults.missProbability)
            add("miss" + viz::formatNumber("%g", 100.0 * config.missProbability));
        if (config.noiseScale != defaults.noiseScale)
            add("noise" + viz::formatNumber("%g", config.noiseScale) + "x");
        if (config.occlusion != defaults.occlusion)
            add("occlusion");
        if (config.firstSolution != defaults.firstSolution)
            add("first_solution");
        if (config.objective != defaults.objective)
            add(config.objective);
        return name.empty() ? "nominal" : name;
    }

    RunRecord makeRunRecord(const std::string &scenario, const std::string &set, const SimulationResult &r)
    {
        RunRecord rec;
        rec.scenario = scenario;
        rec.set = set;
        rec.seed = r.seed;
        rec.planned = r.planned;
        rec.reached = r.reachedGoal;
        rec.collided = r.collided;
        rec.stopped = r.stopped;
        rec.collidedWhileMoving = r.collidedWhileMoving;
        rec.frozen = r.frozen();
        rec.timeToGoalRatio = r.timeToGoalRatio();
        rec.totalTime = r.totalTime;
        rec.pathLength = r.pathLength;
        rec.minClearance = r.minClearance;
        rec.replans = r.replans;
        rec.standingTime = r.standingTime;
        rec.standingCpuSeconds = r.standingCpuSeconds;
        rec.standingBudgetSeconds = r.standingBudgetSeconds;
        rec.cycleMs.reserve(r.cycles.size());
        for (const replanning::CycleReport &c : r.cycles)
            rec.cycleMs.push_back(c.planningMs);
        return rec;
    }

    RunSetSummary summarizeRuns(const std::vector<RunRecord> &records)
    {
        RunSetSummary s;
        if (records.empty())
            return s;
        s.scenario = records.front().scenario;
        s.set = records.front().set;
        s.minClearance = INFINITY;
        std::vector<double> allCycles, timeRatios;
        double wall = 0.0, cpu = 0.0, standingCpu = 0.0, standingBudget = 0.0;
        for (const RunRecord &r : records)
        {
            ++s.runs;
            wall += r.wallSeconds;
            cpu += r.cpuSeconds;
            s.standingTime += r.standingTime;
            standingCpu += r.standingCpuSeconds;
            standingBudget += r.standingBudgetSeconds;
            if (r.reached)
            {
                ++s.reached;
                s.totalTimes.push_back(r.totalTime);
                s.pathLengths.push_back(r.pathLength);
                if (std::isfinite(r.timeToGoalRatio))
                    timeRatios.push_back(r.timeToGoalRatio);
            }
            else if (r.collided)
                ++s.collided;
            else if (r.stopped && r.planned)
                ++s.stopped;
            else
                ++s.other;
            s.collidedMoving += r.collided && r.collidedWhileMoving;
            s.collidedStanding += r.collided && !r.collidedWhileMoving;
            s.frozen += r.frozen;
            s.minClearance = std::min(s.minClearance, r.minClearance);
            s.replansTotal += r.replans;
            s.replansMax = std::max(s.replansMax, r.replans);
            allCycles.insert(allCycles.end(), r.cycleMs.begin(), r.cycleMs.end());
            const double p99 = viz::nearestRankPercentile(r.cycleMs, 0.99);
            if (std::isfinite(p99) && p99 >= s.worstRunCycleP99)
            {
                s.worstRunCycleP99 = p99;
                s.worstRunSeed = r.seed;
            }
        }
        s.cycles = static_cast<long>(allCycles.size());
        s.cpuShare = wall > 0.0 ? cpu / wall : NAN;
        s.standingCpuShare = s.standingTime > 0.0 ? standingCpu / s.standingTime : NAN;
        s.standingBudgetShare = s.standingTime > 0.0 ? standingBudget / s.standingTime : NAN;
        s.timeMedian = viz::quantile(s.totalTimes, 0.5);
        s.timeP90 = viz::quantile(s.totalTimes, 0.9);
        s.lengthMedian = viz::quantile(s.pathLengths, 0.5);
        s.lengthP90 = viz::quantile(s.pathLengths, 0.9);
        s.timeRatioMedian = viz::quantile(timeRatios, 0.5);
        s.cycleP50 = viz::nearestRankPercentile(allCycles, 0.5);
        s.cycleP99 = viz::nearestRankPercentile(allCycles, 0.99);
        s.cycleMax = allCycles.empty() ? NAN : *std::max_element(allCycles.begin(), allCycles.end());
        s.timeBox = viz::boxStats(s.totalTimes);
        s.lengthBox = viz::boxStats(s.pathLengths);
        return s;
    }

    std::string summaryMarkdown(const std::vector<RunSetSummary> &summaries)
    {
        std::ostringstream o;
        o << "| set | scenario | runs | reached | stopped | collided | moving / standing | frozen | other | "
             "time median / p90 (s) | time / obstacle-free, median | length median / p90 (m) | min clearance (m) | "
             "cycle ms p50 / p99 / max | worst run p99 (seed) | replans total / max | CPU share | standing (s) | CPU "
             "while standing | planning budget while standing |\n";
        o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const RunSetSummary &s : summaries)
            o << "| " << s.set << " | " << s.scenario << " | " << s.runs << " | " << s.reached << " ("
              << cell(percent(s.reached, s.runs), 0) << " %) | " << s.stopped << " | "
              << (s.collided > 0 ? "**" + std::to_string(s.collided) + "**" : "0") << " | " << s.collidedMoving << " / "
              << s.collidedStanding << " | " << s.frozen << " | " << s.other << " | " << cell(s.timeMedian, 1) << " / "
              << cell(s.timeP90, 1) << " | " << cell(s.timeRatioMedian, 2) << " | " << cell(s.lengthMedian, 1) << " / "
              << cell(s.lengthP90, 1) << " | " << cell(s.minClearance, 2) << " | " << cell(s.cycleP50, 1) << " / "
              << cell(s.cycleP99, 1) << " / " << cell(s.cycleMax, 1) << " | " << cell(s.worstRunCycleP99, 1) << " ("
              << s.worstRunSeed << ") | " << s.replansTotal << " / " << s.replansMax << " | " << cell(s.cpuShare, 2)
              << " | " << cell(s.standingTime, 1) << " | " << cell(s.standingCpuShare, 2) << " | "
              << cell(s.standingBudgetShare, 2) << " |\n";
        return o.str();
    }

    std::string summaryCsv(const std::vector<RunSetSummary> &summaries)
    {
        std::ostringstream o;
        o << "set,scenario,runs,reached,stopped,collided,other,collided_moving,collided_standing,frozen,time_median,"
             "time_p90,time_to_goal_ratio_median,length_median,length_p90,min_clearance,cycles,cycle_ms_p50,cycle_ms_"
             "p99,cycle_ms_max,worst_run_cycle_ms_p99,worst_run_seed,"
             "replans_total,replans_max,cpu_share,standing_s,standing_cpu_share,standing_budget_share\n";
        const auto num = [](double v) { return std::isfinite(v) ? formatRoundTrip(v) : std::string(); };
        for (const RunSetSummary &s : summaries)
            o << csvField(s.set) << "," << csvField(s.scenario) << "," << s.runs << "," << s.reached << "," << s.stopped
              << "," << s.collided << "," << s.other << "," << s.collidedMoving << "," << s.collidedStanding << ","
              << s.frozen << "," << num(s.timeMedian) << "," << num(s.timeP90) << "," << num(s.timeRatioMedian) << ","
              << num(s.lengthMedian) << "," << num(s.lengthP90) << "," << num(s.minClearance) << "," << s.cycles << ","
              << num(s.cycleP50) << "," << num(s.cycleP99) << "," << num(s.cycleMax) << "," << num(s.worstRunCycleP99)
              << "," << s.worstRunSeed << "," << s.replansTotal << "," << s.replansMax << "," << num(s.cpuShare) << ","
              << num(s.standingTime) << "," << num(s.standingCpuShare) << "," << num(s.standingBudgetShare) << "\n";
        return o.str();
    }

    std::string summaryJson(const std::vector<RunSetSummary> &summaries, const std::string &extraJsonMembers)
    {
        nlohmann::ordered_json j = extraJsonMembers.empty()
                                       ? nlohmann::ordered_json::object()
                                       : nlohmann::ordered_json::parse("{" + extraJsonMembers + "}");
        j["summaries"] = nlohmann::ordered_json::array();
        for (const RunSetSummary &s : summaries)
            j["summaries"].push_back(summaryObject(s));
        return dumpJson(j, 2) + "\n";
    }

    std::string runsCsv(const std::vector<RunRecord> &records)
    {
        std::ostringstream o;
        o << "set,scenario,seed,planned,reached_goal,collided,stopped,collided_while_moving,frozen,total_time,"
             "time_to_goal_ratio,path_length,min_clearance,replans,cycles,cycle_ms_p99,cycle_ms_max,wall_s,cpu_s,"
             "standing_s,"
             "standing_cpu_s,standing_budget_s\n";
        for (const RunRecord &r : records)
        {
            const double mx = r.cycleMs.empty() ? NAN : *std::max_element(r.cycleMs.begin(), r.cycleMs.end());
            const double p99 = viz::nearestRankPercentile(r.cycleMs, 0.99);
            o << csvField(r.set) << "," << csvField(r.scenario) << "," << r.seed << "," << r.planned << "," << r.reached
              << "," << r.collided << "," << r.stopped << "," << r.collidedWhileMoving << "," << r.frozen << ","
              << formatRoundTrip(r.totalTime) << ","
              << (std::isfinite(r.timeToGoalRatio) ? formatRoundTrip(r.timeToGoalRatio) : "") << ","
              << formatRoundTrip(r.pathLength) << "," << formatRoundTrip(r.minClearance) << "," << r.replans << ","
              << r.cycleMs.size() << "," << (std::isfinite(p99) ? formatRoundTrip(p99) : "") << ","
              << (std::isfinite(mx) ? formatRoundTrip(mx) : "")
              << ","
              // 0 means not measured (lastmile simulate does not time its runs): an empty field, not a 0 s run.
              << (r.wallSeconds > 0.0 ? formatRoundTrip(r.wallSeconds) : "") << ","
              << (r.wallSeconds > 0.0 ? formatRoundTrip(r.cpuSeconds) : "") << "," << formatRoundTrip(r.standingTime)
              << "," << formatRoundTrip(r.standingCpuSeconds) << "," << formatRoundTrip(r.standingBudgetSeconds)
              << "\n";
        }
        return o.str();
    }

    std::string summarySvg(const std::vector<RunSetSummary> &summaries, const std::string &title)
    {
        // One row of two panels per set, sets in order of first appearance.
        std::vector<std::string> sets;
        for (const RunSetSummary &s : summaries)
            if (std::find(sets.begin(), sets.end(), s.set) == sets.end())
                sets.push_back(s.set);
        std::vector<viz::BoxPanel> panels;
        for (const std::string &set : sets)
        {
            viz::BoxPanel time{set + ": total time (s), runs that reached the goal", {}},
                length{set + ": path length (m), runs that reached the goal", {}};
            for (const RunSetSummary &s : summaries)
                if (s.set == set)
                {
                    time.groups.push_back({s.scenario, s.totalTimes});
                    length.groups.push_back({s.scenario, s.pathLengths});
                }
            panels.push_back(std::move(time));
            panels.push_back(std::move(length));
        }
        return viz::drawBoxPlotSvg(panels, 2, title);
    }

    const std::vector<std::string> &summaryFiles()
    {
        static const std::vector<std::string> files{"summary.json", "summary.csv", "summary.svg"};
        return files;
    }

    void writeSummaryFiles(OutputSet &outputs, const std::string &dir, const std::vector<RunSetSummary> &summaries,
                           const std::string &title, const std::string &extraJsonMembers)
    {
        const std::vector<std::string> contents{summaryJson(summaries, extraJsonMembers), summaryCsv(summaries),
                                                summarySvg(summaries, title)};
        const std::vector<std::string> &files = summaryFiles();
        for (std::size_t i = 0; i < files.size(); ++i)
            outputs.write(dir + "/" + files[i], contents[i]);
    }

    void writeSummaryFiles(const std::string &dir, const std::vector<RunSetSummary> &summaries,
                           const std::string &title, const std::string &extraJsonMembers)
    {
        OutputSet outputs;
        outputs.addFolder(dir, "");
        for (const std::string &f : summaryFiles())
            outputs.add(dir + "/" + f, "");
        writeSummaryFiles(outputs, dir, summaries, title, extraJsonMembers);
        outputs.commit();
    }
} // namespace lastmile::sim
