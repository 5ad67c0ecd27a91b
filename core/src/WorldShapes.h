#pragma once

#include <cmath>
#include <utility>
#include <variant>

#include "lastmile/core/Scenario.h"

namespace lastmile::detail
{
    /** Adds the axis-aligned box [x0, x1] x [y0, y1] as a counter-clockwise polygon. */
    inline void addBox(Scenario &sc, double x0, double y0, double x1, double y1)
    {
        PolygonObstacle p;
        p.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        sc.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>, std::move(p));
    }

    /** Adds the length x width rectangle centred on \e centre, turned by \e yaw, counter-clockwise. */
    inline void addTurnedBox(Scenario &sc, const Eigen::Vector2d &centre, double yaw, double length, double width)
    {
        const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), n(-std::sin(yaw), std::cos(yaw));
        const Eigen::Vector2d a = 0.5 * length * u, b = 0.5 * width * n;
        PolygonObstacle p;
        p.vertices = {centre - a - b, centre + a - b, centre + a + b, centre - a + b};
        sc.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>, std::move(p));
    }
} // namespace lastmile::detail
