#include "sim/RunSummary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "BoxPlotSvg.h"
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

        std::string jsonString(const std::string &s)
        {
            std::string out = "\"";
            for (char c : s)
            {
                if (c == '"' || c == '\\')
                    out += '\\';
                out += c;
            }
            return out + "\"";
        }

        std::string boxJson(const viz::BoxStats &b)
        {
            std::ostringstream o;
            o << "{\"n\": " << b.n;
            if (b.n > 0)
            {
                o << ", \"min\": " << jsonNumber(b.min) << ", \"q1\": " << jsonNumber(b.q1)
                  << ", \"median\": " << jsonNumber(b.median) << ", \"q3\": " << jsonNumber(b.q3)
                  << ", \"max\": " << jsonNumber(b.max) << ", \"whisker_low\": " << jsonNumber(b.whiskerLow)
                  << ", \"whisker_high\": " << jsonNumber(b.whiskerHigh) << ", \"outliers\": [";
                for (std::size_t i = 0; i < b.outliers.size(); ++i)
                    o << (i ? ", " : "") << jsonNumber(b.outliers[i]);
                o << "]";
            }
            return o.str() + "}";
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
        if (config.shortcutPaths != defaults.shortcutPaths)
            add("shortcut");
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
        rec.totalTime = r.totalTime;
        rec.pathLength = r.pathLength;
        rec.minClearance = r.minClearance;
        rec.replans = r.replans;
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
        std::vector<double> allCycles;
        double wall = 0.0, cpu = 0.0;
        for (const RunRecord &r : records)
        {
            ++s.runs;
            wall += r.wallSeconds;
            cpu += r.cpuSeconds;
            if (r.reached)
            {
                ++s.reached;
                s.totalTimes.push_back(r.totalTime);
                s.pathLengths.push_back(r.pathLength);
            }
            else if (r.collided)
                ++s.collided;
            else if (r.stopped && r.planned)
                ++s.stopped;
            else
                ++s.other;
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
        s.timeMedian = viz::quantile(s.totalTimes, 0.5);
        s.timeP90 = viz::quantile(s.totalTimes, 0.9);
        s.lengthMedian = viz::quantile(s.pathLengths, 0.5);
        s.lengthP90 = viz::quantile(s.pathLengths, 0.9);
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
        o << "| set | scenario | runs | reached | stopped | collided | other | time median / p90 (s) | "
             "length median / p90 (m) | min clearance (m) | cycle ms p50 / p99 / max | worst run p99 (seed) | "
             "replans total / max | CPU share |\n";
        o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const RunSetSummary &s : summaries)
            o << "| " << s.set << " | " << s.scenario << " | " << s.runs << " | " << s.reached << " ("
              << cell(percent(s.reached, s.runs), 0) << " %) | " << s.stopped << " | "
              << (s.collided > 0 ? "**" + std::to_string(s.collided) + "**" : "0") << " | " << s.other << " | "
              << cell(s.timeMedian, 1) << " / " << cell(s.timeP90, 1) << " | " << cell(s.lengthMedian, 1) << " / "
              << cell(s.lengthP90, 1) << " | " << cell(s.minClearance, 2) << " | " << cell(s.cycleP50, 1) << " / "
              << cell(s.cycleP99, 1) << " / " << cell(s.cycleMax, 1) << " | " << cell(s.worstRunCycleP99, 1) << " ("
              << s.worstRunSeed << ") | " << s.replansTotal << " / " << s.replansMax << " | " << cell(s.cpuShare, 2)
              << " |\n";
        return o.str();
    }

    std::string summaryCsv(const std::vector<RunSetSummary> &summaries)
    {
        std::ostringstream o;
        o << "set,scenario,runs,reached,stopped,collided,other,time_median,time_p90,length_median,length_p90,"
             "min_clearance,cycles,cycle_ms_p50,cycle_ms_p99,cycle_ms_max,worst_run_cycle_ms_p99,worst_run_seed,"
             "replans_total,replans_max,cpu_share\n";
        const auto num = [](double v) { return std::isfinite(v) ? formatRoundTrip(v) : std::string(); };
        for (const RunSetSummary &s : summaries)
            o << s.set << "," << s.scenario << "," << s.runs << "," << s.reached << "," << s.stopped << ","
              << s.collided << "," << s.other << "," << num(s.timeMedian) << "," << num(s.timeP90) << ","
              << num(s.lengthMedian) << "," << num(s.lengthP90) << "," << num(s.minClearance) << "," << s.cycles << ","
              << num(s.cycleP50) << "," << num(s.cycleP99) << "," << num(s.cycleMax) << "," << num(s.worstRunCycleP99)
              << "," << s.worstRunSeed << "," << s.replansTotal << "," << s.replansMax << "," << num(s.cpuShare)
              << "\n";
        return o.str();
    }

    std::string summaryJson(const std::vector<RunSetSummary> &summaries, const std::string &extraJsonMembers)
    {
        std::ostringstream o;
        o << "{\n";
        if (!extraJsonMembers.empty())
            o << "  " << extraJsonMembers << ",\n";
        o << "  \"summaries\": [";
        for (std::size_t i = 0; i < summaries.size(); ++i)
        {
            const RunSetSummary &s = summaries[i];
            o << (i ? "," : "") << "\n    {\"set\": " << jsonString(s.set)
              << ", \"scenario\": " << jsonString(s.scenario) << ", \"runs\": " << s.runs
              << ", \"reached\": " << s.reached << ", \"stopped\": " << s.stopped << ", \"collided\": " << s.collided
              << ", \"other\": " << s.other << ",\n     \"total_time_median\": " << jsonNumber(s.timeMedian)
              << ", \"total_time_p90\": " << jsonNumber(s.timeP90)
              << ", \"path_length_median\": " << jsonNumber(s.lengthMedian)
              << ", \"path_length_p90\": " << jsonNumber(s.lengthP90)
              << ", \"min_clearance\": " << jsonNumber(s.minClearance) << ",\n     \"cycles\": " << s.cycles
              << ", \"cycle_ms_p50\": " << jsonNumber(s.cycleP50) << ", \"cycle_ms_p99\": " << jsonNumber(s.cycleP99)
              << ", \"cycle_ms_max\": " << jsonNumber(s.cycleMax)
              << ", \"worst_run_cycle_ms_p99\": " << jsonNumber(s.worstRunCycleP99)
              << ", \"worst_run_seed\": " << s.worstRunSeed << ", \"replans_total\": " << s.replansTotal
              << ", \"replans_max\": " << s.replansMax << ", \"cpu_share\": " << jsonNumber(s.cpuShare)
              << ",\n     \"total_time_box\": " << boxJson(s.timeBox)
              << ",\n     \"path_length_box\": " << boxJson(s.lengthBox) << "}";
        }
        o << "\n  ]\n}\n";
        return o.str();
    }

    std::string runsCsv(const std::vector<RunRecord> &records)
    {
        std::ostringstream o;
        o << "set,scenario,seed,planned,reached_goal,collided,stopped,total_time,path_length,min_clearance,replans,"
             "cycles,cycle_ms_p99,cycle_ms_max,wall_s,cpu_s\n";
        for (const RunRecord &r : records)
        {
            const double mx = r.cycleMs.empty() ? NAN : *std::max_element(r.cycleMs.begin(), r.cycleMs.end());
            const double p99 = viz::nearestRankPercentile(r.cycleMs, 0.99);
            o << r.set << "," << r.scenario << "," << r.seed << "," << r.planned << "," << r.reached << ","
              << r.collided << "," << r.stopped << "," << formatRoundTrip(r.totalTime) << ","
              << formatRoundTrip(r.pathLength) << "," << formatRoundTrip(r.minClearance) << "," << r.replans << ","
              << r.cycleMs.size() << "," << (std::isfinite(p99) ? formatRoundTrip(p99) : "") << ","
              << (std::isfinite(mx) ? formatRoundTrip(mx) : "")
              << ","
              // 0 means not measured (lastmile simulate does not time its runs): an empty field, not a 0 s run.
              << (r.wallSeconds > 0.0 ? formatRoundTrip(r.wallSeconds) : "") << ","
              << (r.wallSeconds > 0.0 ? formatRoundTrip(r.cpuSeconds) : "") << "\n";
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

    void writeSummaryFiles(const std::string &dir, const std::vector<RunSetSummary> &summaries,
                           const std::string &title, const std::string &extraJsonMembers)
    {
        std::filesystem::create_directories(dir);
        writeFileAtomically(dir + "/summary.json", summaryJson(summaries, extraJsonMembers));
        writeFileAtomically(dir + "/summary.csv", summaryCsv(summaries));
        writeFileAtomically(dir + "/summary.svg", summarySvg(summaries, title));
    }
} // namespace lastmile::sim
