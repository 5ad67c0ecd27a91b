#pragma once

#include <cmath>
#include <vector>

#include "TrackingTestSupport.h"

namespace lastmile::timing::test
{
    /** Waypoints along a circular arc, every ~0.5 m, at speed v from time t (appended to txy). */
    inline void appendArc(std::vector<std::array<double, 3>> &txy, double cx, double cy, double r, double a0, double a1,
                          double v)
    {
        const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / 0.5)));
        for (int i = 1; i <= n; ++i)
        {
            const double a = a0 + (a1 - a0) * i / n;
            const double t = txy.back()[0] + std::abs(a1 - a0) * r / n / v;
            txy.push_back({t, cx + r * std::cos(a), cy + r * std::sin(a)});
        }
    }

    /** Two cars crossing at right angles, 1.5 s apart at the crossing point (closest approach ~2.1 m). */
    inline std::vector<MovingObstacle> perpendicularCrossing()
    {
        return {scripted("a", ObstacleShape::box(4.0, 1.8), {{{0.0, -20.0, 0.0}, {20.0, 20.0, 0.0}}}),
                scripted("b", ObstacleShape::box(4.0, 1.8), {{{1.5, 0.0, -20.0}, {21.5, 0.0, 20.0}}})};
    }

    /** Two cars meeting head-on in neighbouring lanes, centres 1.8 m apart, 5 m/s closing speed. */
    inline std::vector<MovingObstacle> headOnPassing()
    {
        return {scripted("a", ObstacleShape::box(4.0, 1.8), {{{0.0, -25.0, 0.9}, {20.0, 25.0, 0.9}}}),
                scripted("b", ObstacleShape::box(4.0, 1.8), {{{0.0, 25.0, -0.9}, {20.0, -25.0, -0.9}}})};
    }

    /** Head-on passing plus a pedestrian crossing the road, 2.9 m from each car as it passes. */
    inline std::vector<MovingObstacle> passingWithPedestrian()
    {
        std::vector<MovingObstacle> o = headOnPassing();
        o.push_back(scripted("walker", ObstacleShape::disk(0.35), {{{0.0, 8.0, -12.0}, {20.0, 8.0, 12.0}}}));
        return o;
    }

    /** Four targets: the crossing pair, a turning car (90 degrees on a 6 m arc at 2 m/s) and a pedestrian. */
    inline std::vector<MovingObstacle> fourTargets()
    {
        std::vector<MovingObstacle> o = perpendicularCrossing();
        std::vector<std::array<double, 3>> turn{{0.0, -20.0, 8.0}, {6.0, -8.0, 8.0}};
        appendArc(turn, -8.0, 14.0, 6.0, -M_PI / 2, 0.0, 2.0);
        turn.push_back({turn.back()[0] + 5.0, -2.0, 24.0});
        o.push_back(scripted("turner", ObstacleShape::box(4.5, 2.0), turn));
        o.push_back(
            scripted("walker", ObstacleShape::disk(0.35), {{{0.0, 6.0, -10.0}, {8.0, 6.0, -2.0}, {16.0, 14.0, -2.0}}}));
        return o;
    }
} // namespace lastmile::timing::test
