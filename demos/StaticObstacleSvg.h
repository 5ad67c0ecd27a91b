#pragma once

#include <string>

#include "SvgCanvas.h"
#include "lastmile/core/StaticObstacles.h"

namespace lastmile::viz
{
    /**
     * \brief Draws one static obstacle: disks, polygons and points in \e style, the occupied cells of an
     * occupancy grid (turned by its yaw about its origin) in \e cellStyle.
     */
    void drawStaticObstacle(SvgCanvas &canvas, const StaticObstacle &obstacle, const std::string &style,
                            const std::string &cellStyle);
} // namespace lastmile::viz
