#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::test
{
    /**
     * \brief The independent checks of a returned path: the exact car rectangle against every static
     * obstacle and the bounds every 2 cm, |kappa| <= max_curvature, the curvature rate, forward only,
     * no position jump, continuous junctions, every edge shorter than the car (the timing layer relies
     * on it), starting at the start, ending in the goal region. Returns the first failed check, or an
     * empty string when the path passes.
     */
    inline std::string firstPathViolation(const Scenario &sc, const std::vector<CurveSegment> &segs)
    {
        if (segs.empty())
            return "empty path";
        const VehicleParams &v = sc.vehicle;
        const GeometricPath dense = sampleSegments(segs, 0.02);
        const double rate = std::isfinite(v.maxCurvatureRate) ? v.maxCurvatureRate : 1e9;
        std::ostringstream why;
        for (std::size_t i = 0; i < dense.size(); ++i)
        {
            const PathNode &n = dense[i];
            if (rectangleHitsStaticObstacle(n.pose, sc))
                why << "rectangle collision at s = " << n.s;
            else if (!rectangleInsideBounds(orientedRectangle(n.pose, v.length, v.width), sc.bounds))
                why << "out of bounds at s = " << n.s;
            else if (std::abs(n.kappa) > v.maxCurvature * (1 + 1e-9))
                why << "|kappa| above the limit at s = " << n.s;
            else if (i > 0)
            {
                const double ds = n.s - dense[i - 1].s;
                if (!(ds > 0.0))
                    why << "not forward at s = " << n.s;
                else if (std::abs(n.kappa - dense[i - 1].kappa) > rate * ds * (1 + 1e-6) + 1e-9)
                    why << "curvature rate above the limit at s = " << n.s;
                else if (std::hypot(n.pose.x - dense[i - 1].pose.x, n.pose.y - dense[i - 1].pose.y) > ds + 1e-6)
                    why << "position jump at s = " << n.s;
            }
            if (!why.str().empty())
                return why.str();
        }
        for (std::size_t i = 1; i < segs.size(); ++i)
        {
            const PathNode e = segs[i - 1].end();
            const PathNode &b = segs[i].start;
            if (std::hypot(e.pose.x - b.pose.x, e.pose.y - b.pose.y) > 1e-6 ||
                std::abs(angleDifference(e.pose.theta, b.pose.theta)) > 1e-6 || std::abs(e.kappa - b.kappa) > 1e-6)
                return "discontinuous junction before segment " + std::to_string(i);
        }
        for (const CurveSegment &s : segs)
            if (!(s.curve.length() < v.length))
                return "an edge is not shorter than the car";
        const PathNode &first = dense.front();
        if (std::hypot(first.pose.x - sc.start.pose.x, first.pose.y - sc.start.pose.y) > 1e-9 ||
            std::abs(first.kappa - sc.start.kappa) > 1e-9)
            return "does not start at the start";
        const Pose2 end = dense.back().pose;
        if (std::hypot(end.x - sc.goal.pose.x, end.y - sc.goal.pose.y) > sc.goal.positionTolerance ||
            std::abs(angleDifference(end.theta, sc.goal.pose.theta)) > sc.goal.headingTolerance)
            return "does not end in the goal region";
        return "";
    }
} // namespace lastmile::test
