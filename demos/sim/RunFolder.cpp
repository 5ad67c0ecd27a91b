#include "sim/RunFolder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <variant>

#include "SvgCanvas.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Geometry2D.h"

namespace lastmile::sim
{
    namespace
    {
        std::string number(double v)
        {
            return std::isfinite(v) ? formatRoundTrip(v) : std::string("null");
        }

        std::vector<Eigen::Vector2d> corners(const Pose2 &pose, double length, double width)
        {
            const RectangleCorners c = orientedRectangle(pose, length, width);
            return {c.begin(), c.end()};
        }

        /** Speed colour: blue (standing) through green to red (max speed). */
        std::string speedColour(double v, double vmax)
        {
            const double u = std::clamp(vmax > 0.0 ? v / vmax : 0.0, 0.0, 1.0);
            const double hue = 240.0 * (1.0 - u);
            char buf[48];
            std::snprintf(buf, sizeof buf, "hsl(%.0f,85%%,45%%)", hue);
            return buf;
        }

        void drawStatic(viz::SvgCanvas &svg, const Scenario &scenario)
        {
            const std::string style = "fill='#bbb' stroke='#777' stroke-width='1'";
            for (const StaticObstacle &o : scenario.staticObstacles)
            {
                if (const auto *d = std::get_if<DiskObstacle>(&o))
                    svg.circle(d->centre, d->radius, style);
                else if (const auto *p = std::get_if<PolygonObstacle>(&o))
                    svg.polygon(p->vertices, style);
                else if (const auto *pts = std::get_if<PointsObstacle>(&o))
                    for (const auto &q : pts->points)
                        svg.circle(q, pts->radius, style);
                else if (const auto *g = std::get_if<OccupancyGridObstacle>(&o))
                    for (int r = 0; r < g->rows; ++r)
                        for (int c = 0; c < g->cols; ++c)
                            if (g->isOccupied(c, r))
                                svg.rect(g->origin.x() + c * g->resolution, g->origin.y() + r * g->resolution,
                                         g->origin.x() + (c + 1) * g->resolution,
                                         g->origin.y() + (r + 1) * g->resolution, "fill='#bbb'");
            }
        }
    } // namespace

    std::string metricsJson(const Scenario &scenario, const SimulationResult &r)
    {
        std::ostringstream o;
        o << "{\n  \"scenario\": \"" << scenario.name << "\",\n  \"seed\": " << r.seed
          << ",\n  \"planned\": " << (r.planned ? "true" : "false")
          << ",\n  \"reached_goal\": " << (r.reachedGoal ? "true" : "false")
          << ",\n  \"collided\": " << (r.collided ? "true" : "false")
          << ",\n  \"stopped\": " << (r.stopped ? "true" : "false")
          << ",\n  \"collision_time\": " << (r.collided ? number(r.collisionTime) : "null")
          << ",\n  \"total_time\": " << number(r.totalTime) << ",\n  \"path_length\": " << number(r.pathLength)
          << ",\n  \"min_clearance\": " << number(r.minClearance)
          << ",\n  \"min_clearance_moving\": " << number(r.minClearanceMoving)
          << ",\n  \"min_clearance_static\": " << number(r.minClearanceStatic) << ",\n  \"replans\": " << r.replans
          << ",\n  \"cycles\": " << r.cycles.size() << ",\n  \"planning_ms_max\": " << number(r.planningMsMax)
          << ",\n  \"planning_ms_p99\": " << number(r.planningMsP99)
          << ",\n  \"initial_planning_ms\": " << number(r.initialPlanningMs) << "\n}\n";
        return o.str();
    }

    std::string obstaclesCsv(const SimulationResult &r)
    {
        std::string out = "t,id,x,y,theta\n";
        for (const ObstacleRow &row : r.obstacles)
            out += formatRoundTrip(row.t) + "," + row.id + "," + formatRoundTrip(row.pose.x) + "," +
                   formatRoundTrip(row.pose.y) + "," + formatRoundTrip(row.pose.theta) + "\n";
        return out;
    }

    std::string cyclesCsv(const SimulationResult &r)
    {
        std::string out = "t,outcome,planning_ms,tracks,replan_attempted\n";
        for (const CycleRecord &c : r.cycles)
            out += formatRoundTrip(c.t) + "," + toString(c.outcome) + "," + formatRoundTrip(c.planningMs) + "," +
                   std::to_string(c.tracks) + "," + (c.replanAttempted ? "1" : "0") + "\n";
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
              << " (trace colour: speed, blue 0 to red " << veh.maxSpeed << " m/s)";
        svg.raw("<text x='8' y='16' font-size='13' fill='#222'>" + title.str() + "</text>");
        return svg.str();
    }

    void writeRunFolder(const std::string &dir, const Scenario &scenario, const SimulationResult &result)
    {
        std::filesystem::create_directories(dir);
        writeTrajectoryCsv(dir + "/trace.csv", result.trace);
        writeFileAtomically(dir + "/obstacles.csv", obstaclesCsv(result));
        writeFileAtomically(dir + "/metrics.json", metricsJson(scenario, result));
        writeFileAtomically(dir + "/run.svg", runSvg(scenario, result));
        writeFileAtomically(dir + "/cycles.csv", cyclesCsv(result));
    }
} // namespace lastmile::sim
