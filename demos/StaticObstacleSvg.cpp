#include "StaticObstacleSvg.h"

#include "lastmile/core/GridRectangles.h"

#include <variant>
#include <vector>

namespace lastmile::viz
{
    namespace
    {
        /** The occupied cells as the collision model holds them: merged rectangles, not one element per cell. */
        void drawGridCells(SvgCanvas &canvas, const OccupancyGridObstacle &g, const std::string &cellStyle)
        {
            for (const CellRectangle &r : mergeOccupiedCells(g))
            {
                const int col1 = r.col + r.cols;
                const int row1 = r.row + r.rows;
                if (g.yaw == 0.0)
                    canvas.rect(g.origin.x() + r.col * g.resolution, g.origin.y() + r.row * g.resolution,
                                g.origin.x() + col1 * g.resolution, g.origin.y() + row1 * g.resolution, cellStyle);
                else
                    canvas.polygon({g.gridToWorld(r.col, r.row), g.gridToWorld(col1, r.row), g.gridToWorld(col1, row1),
                                    g.gridToWorld(r.col, row1)},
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
