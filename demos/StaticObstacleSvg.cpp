#include "StaticObstacleSvg.h"

#include <variant>
#include <vector>

namespace lastmile::viz
{
    namespace
    {
        void drawGridCells(SvgCanvas &canvas, const OccupancyGridObstacle &g, const std::string &cellStyle)
        {
            for (int row = 0; row < g.rows; ++row)
                for (int col = 0; col < g.cols; ++col)
                {
                    if (!g.isOccupied(col, row))
                        continue;
                    if (g.yaw == 0.0)
                        canvas.rect(g.origin.x() + col * g.resolution, g.origin.y() + row * g.resolution,
                                    g.origin.x() + (col + 1) * g.resolution, g.origin.y() + (row + 1) * g.resolution,
                                    cellStyle);
                    else
                        canvas.polygon({g.gridToWorld(col, row), g.gridToWorld(col + 1, row),
                                        g.gridToWorld(col + 1, row + 1), g.gridToWorld(col, row + 1)},
                                       cellStyle);
                }
        }
    } // namespace

    void drawStaticObstacle(SvgCanvas &canvas, const StaticObstacle &obstacle, const std::string &style,
                            const std::string &cellStyle)
    {
        if (const auto *d = std::get_if<DiskObstacle>(&obstacle))
            canvas.circle(d->centre, d->radius, style);
        else if (const auto *p = std::get_if<PolygonObstacle>(&obstacle))
            canvas.polygon(p->vertices, style);
        else if (const auto *pts = std::get_if<PointsObstacle>(&obstacle))
            for (const auto &q : pts->points)
                canvas.circle(q, pts->radius, style);
        else if (const auto *g = std::get_if<OccupancyGridObstacle>(&obstacle))
            drawGridCells(canvas, *g, cellStyle);
    }
} // namespace lastmile::viz
