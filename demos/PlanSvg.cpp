#include "PlanSvg.h"

#include <cstdio>
#include <variant>

#include "StaticObstacleSvg.h"
#include "SvgCanvas.h"
#include "lastmile/core/Footprint.h"

namespace lastmile::viz
{
    namespace
    {
        std::vector<Eigen::Vector2d> curvePoints(const CurveSegment &seg, double spacing)
        {
            std::vector<Eigen::Vector2d> pts;
            for (const PathNode &n : seg.curve.sample(spacing))
            {
                const PathNode w = seg.at(n.s);
                pts.emplace_back(w.pose.x, w.pose.y);
            }
            return pts;
        }

        void drawObstacle(SvgCanvas &c, const StaticObstacle &o)
        {
            drawStaticObstacle(c, o, "fill='#9a9a9a' stroke='#555' stroke-width='1'", "fill='#9a9a9a'");
        }

        const char *const FORWARD_PATH_STYLE = "stroke='#000' stroke-width='2.5'";
        const char *const REVERSE_PATH_STYLE =
            "class='reverse' stroke='#d9480f' stroke-width='2.5' stroke-dasharray='7 4'";

        /** The driven path: one polyline per direction stretch, a circle at every cusp. */
        void drawDrivenPath(SvgCanvas &c, const GeometricPath &dense)
        {
            const std::vector<DirectionStretch> stretches = directionStretches(dense);
            for (const DirectionStretch &d : stretches)
                c.polyline(d.points, d.reverse ? REVERSE_PATH_STYLE : FORWARD_PATH_STYLE);
            for (std::size_t k = 1; k < stretches.size(); ++k)
                c.circle(stretches[k].points.front(), 5.0 / c.scale(),
                         "class='cusp' fill='#fff' stroke='#d9480f' stroke-width='2'");
        }

        void drawCar(SvgCanvas &c, const CircleFootprint &fp, const Pose2 &pose, const std::string &style)
        {
            const auto corners = fp.rectangleCorners(pose);
            c.polygon(std::vector<Eigen::Vector2d>(corners.begin(), corners.end()), style);
        }
    } // namespace

    std::string renderPlanSvg(const Scenario &scenario, const CurveBiRRT &planner,
                              const std::vector<CurveSegment> &solution, double footprintSpacing)
    {
        const Bounds &b = scenario.bounds;
        SvgCanvas c(b.xmin, b.ymin, b.xmax, b.ymax, 900.0);
        c.rect(b.xmin, b.ymin, b.xmax, b.ymax, "fill='#ffffff' stroke='#333' stroke-width='2'");
        for (const auto &o : scenario.staticObstacles)
            drawObstacle(c, o);
        const double treeSpacing = 0.25;
        const auto drawTree = [&](int tag, const std::string &style)
        {
            for (const CurveSegment &e : planner.treeEdges(tag))
                c.polyline(curvePoints(e, treeSpacing), e.start.reverse ? style + " stroke-dasharray='3 2'" : style);
        };
        drawTree(CurveBiRRT::START_TREE_TAG, "stroke='#2f6fdf' stroke-width='1' stroke-opacity='0.7'");
        drawTree(CurveBiRRT::GOAL_TREE_TAG, "stroke='#2a9d3a' stroke-width='1' stroke-opacity='0.7'");
        for (const auto &s : planner.samples())
            c.circle(s.point, 2.0 / c.scale(), s.fromMixture ? "fill='#ff8c00'" : "fill='#d62728'");

        const CircleFootprint fp(scenario.vehicle.length, scenario.vehicle.width);
        if (!planner.firstSolutionSegments().empty()) // faded under the final path (the same path without improvement)
        {
            std::vector<Eigen::Vector2d> first;
            for (const PathNode &n : sampleSegments(planner.firstSolutionSegments(), 0.05))
                first.emplace_back(n.pose.x, n.pose.y);
            c.polyline(first, "class='first-solution' stroke='#7a3fbf' stroke-width='2.5' stroke-opacity='0.35' "
                              "stroke-dasharray='6 4'");
        }
        if (!solution.empty())
        {
            const GeometricPath dense = sampleSegments(solution, 0.05);
            double nextCar = 0.0;
            for (const PathNode &n : dense)
            {
                if (n.s >= nextCar)
                {
                    drawCar(c, fp, n.pose, "fill='none' stroke='#000' stroke-width='0.8' stroke-opacity='0.6'");
                    nextCar += footprintSpacing;
                }
            }
            drawCar(c, fp, dense.back().pose, "fill='none' stroke='#000' stroke-width='0.8' stroke-opacity='0.6'");
            drawDrivenPath(c, dense);
        }
        drawCar(c, fp, scenario.start.pose, "fill='#2f6fdf' fill-opacity='0.35' stroke='#2f6fdf' stroke-width='1.5'");
        drawCar(c, fp, scenario.goal.pose, "fill='#2a9d3a' fill-opacity='0.35' stroke='#2a9d3a' stroke-width='1.5'");
        char legend[256];
        std::snprintf(legend, sizeof(legend),
                      "<text x='10' y='20' font-size='14' font-family='sans-serif' fill='#222'>%s: %lu nodes, %zu "
                      "samples, sampling %s%s</text>",
                      escapeXml(scenario.name).c_str(), planner.nodeCount(), planner.sampleCount(),
                      planner.getSampling().c_str(), solution.empty() ? ", no path" : "");
        c.raw(legend);
        return c.str();
    }

    std::vector<DirectionStretch> directionStretches(const GeometricPath &path)
    {
        std::vector<DirectionStretch> stretches;
        for (std::size_t i = 0; i < path.size(); ++i)
        {
            const Eigen::Vector2d p(path[i].pose.x, path[i].pose.y);
            const bool cusp = i > 0 && i + 1 < path.size() && path[i].reverse != path[i - 1].reverse;
            if (stretches.empty() || cusp)
            {
                if (cusp)
                    stretches.back().points.push_back(p);
                stretches.push_back({path[i].reverse, {}});
            }
            stretches.back().points.push_back(p);
        }
        return stretches;
    }
} // namespace lastmile::viz
