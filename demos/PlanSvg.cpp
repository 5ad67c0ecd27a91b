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
        for (const CurveSegment &e : planner.treeEdges(CurveBiRRT::START_TREE_TAG))
            c.polyline(curvePoints(e, treeSpacing), "stroke='#2f6fdf' stroke-width='1' stroke-opacity='0.7'");
        for (const CurveSegment &e : planner.treeEdges(CurveBiRRT::GOAL_TREE_TAG))
            c.polyline(curvePoints(e, treeSpacing), "stroke='#2a9d3a' stroke-width='1' stroke-opacity='0.7'");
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
            std::vector<Eigen::Vector2d> pts;
            double nextCar = 0.0;
            for (const PathNode &n : dense)
            {
                pts.emplace_back(n.pose.x, n.pose.y);
                if (n.s >= nextCar)
                {
                    drawCar(c, fp, n.pose, "fill='none' stroke='#000' stroke-width='0.8' stroke-opacity='0.6'");
                    nextCar += footprintSpacing;
                }
            }
            drawCar(c, fp, dense.back().pose, "fill='none' stroke='#000' stroke-width='0.8' stroke-opacity='0.6'");
            c.polyline(pts, "stroke='#000' stroke-width='2.5'");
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
} // namespace lastmile::viz
