#include "sim/RunFolder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <variant>

#include "OutputFormat.h"
#include "PlotPanel.h"
#include "ProfileSvg.h"
#include "StaticObstacleSvg.h"
#include "SvgCanvas.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Geometry2D.h"

namespace lastmile::sim
{
    namespace
    {
        std::vector<Eigen::Vector2d> corners(const Pose2 &pose, double length, double width)
        {
            const RectangleCorners c = orientedRectangle(pose, length, width);
            return {c.begin(), c.end()};
        }

        /** Speed colour of a fraction u of max speed: blue (standing) through green to red (max speed). */
        std::string speedColourOfFraction(double u)
        {
            const double hue = 240.0 * (1.0 - std::clamp(u, 0.0, 1.0));
            char buf[48];
            std::snprintf(buf, sizeof buf, "hsl(%.0f,85%%,45%%)", hue);
            return buf;
        }

        /** Reversing pieces of the driven trace: dashed orange, as `lastmile plan` draws a reversed stretch. */
        const char *const REVERSE_TRACE_STYLE = "stroke='#d9480f' stroke-dasharray='7 4'";

        std::string speedColour(double v, double vmax)
        {
            return speedColourOfFraction(vmax > 0.0 ? std::abs(v) / vmax : 0.0);
        }

        /** Colour bands of the speed map: few enough to merge rows into long polylines. */
        constexpr int SPEED_BANDS = 24;

        /** The colour band of a speed's magnitude. */
        int speedBand(double v, double vmax)
        {
            const double u = std::clamp(vmax > 0.0 ? std::abs(v) / vmax : 0.0, 0.0, 1.0);
            return std::min(SPEED_BANDS - 1, static_cast<int>(u * SPEED_BANDS));
        }

        double bandCentre(int band)
        {
            return (band + 0.5) / SPEED_BANDS;
        }

        double maxTraceSpeed(const Trajectory &trace)
        {
            double v = 0.0;
            for (const TrajectorySample &row : trace)
                v = std::max(v, std::abs(row.v));
            return v;
        }

        void drawStatic(viz::SvgCanvas &svg, const Scenario &scenario)
        {
            for (const StaticObstacle &o : scenario.staticObstacles)
                viz::drawStaticObstacle(svg, o, "fill='#bbb' stroke='#777' stroke-width='1'", "fill='#bbb'");
        }
    } // namespace

    std::string metricsJson(const Scenario &scenario, const SimulationResult &r)
    {
        nlohmann::ordered_json j;
        j["scenario"] = scenario.name;
        j["seed"] = r.seed;
        j["planned"] = r.planned;
        j["reached_goal"] = r.reachedGoal;
        j["collided"] = r.collided;
        j["stopped"] = r.stopped;
        j["collision_time"] = r.collided ? jsonNumber(r.collisionTime) : nlohmann::ordered_json(nullptr);
        j["collided_while_moving"] = r.collidedWhileMoving;
        j["frozen"] = r.frozen();
        j["total_time"] = jsonNumber(r.totalTime);
        j["obstacle_free_time"] = jsonNumber(r.obstacleFreeTime);
        j["time_to_goal_ratio"] = jsonNumber(r.timeToGoalRatio());
        j["path_length"] = jsonNumber(r.pathLength);
        j["min_clearance"] = jsonNumber(r.minClearance);
        j["min_clearance_moving"] = jsonNumber(r.minClearanceMoving);
        j["min_clearance_static"] = jsonNumber(r.minClearanceStatic);
        j["replans"] = r.replans;
        j["cycles"] = r.cycles.size();
        j["planning_ms_max"] = jsonNumber(r.planningMsMax);
        j["planning_ms_p99"] = jsonNumber(r.planningMsP99);
        j["initial_planning_ms"] = jsonNumber(r.initialPlanningMs);
        j["standing_time"] = jsonNumber(r.standingTime);
        j["standing_cpu_share"] = jsonNumber(r.standingCpuShare());
        j["standing_budget_share"] = jsonNumber(r.standingBudgetShare());
        return dumpJson(j, 2) + "\n";
    }

    std::string obstaclesCsv(const SimulationResult &r)
    {
        std::string out = "t,id,x,y,theta\n";
        for (const ObstacleRow &row : r.obstacles)
            out += formatRoundTrip(row.t) + "," + csvField(row.id) + "," + formatRoundTrip(row.pose.x) + "," +
                   formatRoundTrip(row.pose.y) + "," + formatRoundTrip(row.pose.theta) + "\n";
        return out;
    }

    std::string cyclesCsv(const SimulationResult &r)
    {
        std::string out = "t,outcome,planning_ms,tracks,replan_attempted,reason\n";
        for (const replanning::CycleReport &c : r.cycles)
            out += formatRoundTrip(c.t) + "," + toString(c.outcome) + "," + formatRoundTrip(c.planningMs) + "," +
                   std::to_string(c.tracks) + "," + (c.replanAttempted ? "1" : "0") + "," + csvField(c.reason) + "\n";
        return out;
    }

    std::string runSvg(const Scenario &scenario, const SimulationResult &r)
    {
        const Bounds &b = scenario.bounds;
        viz::SvgCanvas svg(b.xmin, b.ymin, b.xmax, b.ymax, 900.0);
        svg.rect(b.xmin, b.ymin, b.xmax, b.ymax, "fill='white' stroke='#333' stroke-width='1'");
        drawStatic(svg, scenario);
        const VehicleParams &veh = scenario.vehicle;
        svg.polygon(corners(scenario.goal.pose, veh.length, veh.width),
                    "fill='none' stroke='#2a2' stroke-width='1.5' stroke-dasharray='4,3'");

        // Footprints once a second, fading from faint (start) to solid (end): Fig. 8, first row.
        const double end = r.trace.empty() ? 0.0 : r.trace.back().t;
        const auto opacity = [end](double t) { return 0.12 + 0.68 * (end > 0.0 ? t / end : 1.0); };
        const std::size_t nObs = scenario.movingObstacles.size();
        std::size_t stride = 1; // rows per second of the trace
        while (stride < r.trace.size() && r.trace[stride].t < 1.0 - 1e-9)
            ++stride;
        for (std::size_t i = 0; i < r.trace.size(); i += stride)
        {
            const TrajectorySample &row = r.trace[i];
            char style[160];
            std::snprintf(style, sizeof style,
                          "fill='#3060d0' fill-opacity='%.3f' stroke='#1a3a80' stroke-width='0.5' class='ego'",
                          0.6 * opacity(row.t));
            svg.polygon(corners({row.x, row.y, row.theta}, veh.length, veh.width), style);
            for (std::size_t k = 0; k < nObs && (i * nObs + k) < r.obstacles.size(); ++k)
            {
                const ObstacleRow &o = r.obstacles[i * nObs + k];
                const MovingObstacle &m = scenario.movingObstacles[k];
                std::snprintf(style, sizeof style,
                              "fill='#d04020' fill-opacity='%.3f' stroke='#802010' stroke-width='0.5' class='obstacle'",
                              0.6 * opacity(o.t));
                if (m.shape.type == ObstacleShape::Type::Disk)
                    svg.circle({o.pose.x, o.pose.y}, m.shape.radius, style);
                else
                    svg.polygon(corners(o.pose, m.shape.length, m.shape.width), style);
            }
        }
        // The driven trace coloured by speed (Fig. 8, second row), in short pieces.
        for (std::size_t i = 0; i + 5 < r.trace.size(); i += 5)
        {
            const TrajectorySample &p = r.trace[i], &q = r.trace[i + 5];
            if (p.v + q.v < 0.0)
                svg.line({p.x, p.y}, {q.x, q.y},
                         std::string(REVERSE_TRACE_STYLE) + " stroke-width='3' class='trace reverse'");
            else
                svg.line({p.x, p.y}, {q.x, q.y},
                         "stroke='" + speedColour(0.5 * (p.v + q.v), veh.maxSpeed) +
                             "' stroke-width='3' stroke-linecap='round' class='trace'");
        }
        std::ostringstream title;
        title << viz::escapeXml(scenario.name) << " seed " << r.seed << ": "
              << (r.collided      ? "COLLIDED"
                  : r.reachedGoal ? "reached goal"
                                  : "stopped")
              << " in " << r.totalTime << " s, min clearance " << r.minClearance << " m, replans " << r.replans
              << " (trace colour: speed, blue 0 to red " << veh.maxSpeed << " m/s"
              << (veh.maxReverseSpeed > 0.0 ? "; reversing dashed orange)" : ")");
        svg.raw("<text x='8' y='16' font-size='13' fill='#222'>" + title.str() + "</text>");
        return svg.str();
    }

    std::string speedMapSvg(const Scenario &scenario, const SimulationResult &r)
    {
        const Bounds &b = scenario.bounds;
        const double W = b.xmax - b.xmin, H = b.ymax - b.ymin;
        // A strip right of the world for the colour bar.
        viz::SvgCanvas svg(b.xmin, b.ymin, b.xmax + 0.16 * W, b.ymax, 1000.0);
        svg.rect(b.xmin, b.ymin, b.xmax, b.ymax, "fill='white' stroke='#333' stroke-width='1'");
        drawStatic(svg, scenario);
        const VehicleParams &veh = scenario.vehicle;
        svg.polygon(corners(scenario.goal.pose, veh.length, veh.width),
                    "fill='none' stroke='#2a2' stroke-width='1.5' stroke-dasharray='4,3'");
        // True paths of the moving obstacles (obstacles.csv rows are step-major).
        const std::size_t nObs = scenario.movingObstacles.size();
        for (std::size_t k = 0; k < nObs; ++k)
        {
            std::vector<Eigen::Vector2d> pts;
            for (std::size_t i = k; i < r.obstacles.size(); i += nObs)
                pts.push_back({r.obstacles[i].pose.x, r.obstacles[i].pose.y});
            if (pts.size() >= 2)
                svg.polyline(pts, "stroke='#d04020' stroke-width='1' stroke-dasharray='3,3' class='obstacle-path'");
        }
        // The trace in runs of rows of one colour band (of |v|) and one direction; each run ends at the
        // next run's first row. Reversing runs are dashed.
        for (std::size_t i = 0; i + 1 < r.trace.size();)
        {
            const int band = speedBand(r.trace[i].v, veh.maxSpeed);
            const bool reversing = r.trace[i].v < 0.0;
            std::vector<Eigen::Vector2d> pts{{r.trace[i].x, r.trace[i].y}};
            std::size_t j = i + 1;
            while (j + 1 < r.trace.size() && speedBand(r.trace[j].v, veh.maxSpeed) == band &&
                   (r.trace[j].v < 0.0) == reversing)
                ++j;
            for (std::size_t k = i + 1; k <= j; ++k)
                pts.push_back({r.trace[k].x, r.trace[k].y});
            svg.polyline(pts, "stroke='" + speedColourOfFraction(bandCentre(band)) + "' stroke-width='4'" +
                                  (reversing ? " stroke-dasharray='7 4' class='speed-trace reverse'"
                                             : " stroke-linecap='round' stroke-linejoin='round' class='speed-trace'"));
            i = j;
        }
        // Colour bar, 0 (bottom) to max_speed (top), ticks in m/s.
        const double x0 = b.xmax + 0.04 * W, x1 = b.xmax + 0.07 * W, y0 = b.ymin + 0.15 * H, y1 = b.ymax - 0.15 * H;
        for (int k = 0; k < SPEED_BANDS; ++k)
            svg.rect(x0, y0 + (y1 - y0) * k / SPEED_BANDS, x1, y0 + (y1 - y0) * (k + 1) / SPEED_BANDS,
                     "fill='" + speedColourOfFraction(bandCentre(k)) + "' class='colourbar'");
        svg.rect(x0, y0, x1, y1, "fill='none' stroke='#333' stroke-width='0.8'");
        for (double v : viz::niceTicks(0.0, veh.maxSpeed, 4))
        {
            const double y = y0 + (y1 - y0) * v / veh.maxSpeed;
            svg.line({x1, y}, {x1 + 0.01 * W, y}, "stroke='#333' stroke-width='1'");
            svg.text({x1 + 0.015 * W, y - 0.004 * H}, viz::formatNumber("%.3g", v), 12.0);
        }
        svg.text({x0, y1 + 0.03 * H}, "speed (m/s)", 12.0);
        std::ostringstream title;
        title << scenario.name << " seed " << r.seed << ": speed along the driven trace, max "
              << viz::formatNumber("%.2f", maxTraceSpeed(r.trace)) << " m/s (limit " << veh.maxSpeed << " m/s)";
        svg.text({b.xmin + 0.01 * W, b.ymax - 0.04 * H}, title.str(), 13.0);
        return svg.str();
    }

    std::string profileSvg(const Scenario &scenario, const SimulationResult &r)
    {
        std::ostringstream title;
        title << scenario.name << " seed " << r.seed << ": speed and acceleration of the driven trace, "
              << (r.collided      ? "COLLIDED"
                  : r.reachedGoal ? "reached goal"
                                  : "stopped")
              << " at " << viz::formatNumber("%.1f", r.totalTime) << " s";
        return viz::drawProfileSvg(r.trace, viz::profileLimits(scenario.vehicle), title.str());
    }

    const std::vector<std::string> &runFolderFiles()
    {
        static const std::vector<std::string> files{"trace.csv",  "obstacles.csv", "metrics.json", "run.svg",
                                                    "cycles.csv", "speed.svg",     "profile.svg"};
        return files;
    }

    std::string trajectoryFileContent(const std::string &path, const Trajectory &trajectory)
    {
        for (const TrajectorySample &r : trajectory)
            for (double v : {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a})
                if (!std::isfinite(v))
                    throw std::runtime_error("cannot write '" + path + "': trajectory holds a non-finite number");
        return formatTrajectoryCsv(trajectory);
    }

    void addRunFolder(OutputSet &outputs, const std::string &dir, const std::string &option)
    {
        outputs.addFolder(dir, option);
        for (const std::string &f : runFolderFiles())
            outputs.add(dir + "/" + f, option);
    }

    void writeRunFolder(OutputSet &outputs, const std::string &dir, const Scenario &scenario,
                        const SimulationResult &result)
    {
        Trajectory trace = result.trace;
        snapRoundingToLimits(trace, scenario.vehicle);
        const std::string tracePath = dir + "/trace.csv";
        // Every content first: a failure to build one writes nothing.
        const std::vector<std::string> contents{trajectoryFileContent(tracePath, trace),
                                                obstaclesCsv(result),
                                                metricsJson(scenario, result),
                                                runSvg(scenario, result),
                                                cyclesCsv(result),
                                                speedMapSvg(scenario, result),
                                                profileSvg(scenario, result)};
        const std::vector<std::string> &files = runFolderFiles();
        for (std::size_t i = 0; i < files.size(); ++i)
            outputs.write(dir + "/" + files[i], contents[i]);
    }

    void writeRunFolder(const std::string &dir, const Scenario &scenario, const SimulationResult &result)
    {
        OutputSet outputs;
        addRunFolder(outputs, dir, "");
        writeRunFolder(outputs, dir, scenario, result);
        outputs.commit();
    }
} // namespace lastmile::sim
