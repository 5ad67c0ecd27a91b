#pragma once

#include <vector>

#include "lastmile/core/StaticObstacles.h"

namespace lastmile
{
    /** \brief A block of grid cells: columns [col, col + cols) by rows [row, row + rows). */
    struct CellRectangle
    {
        int col{0};
        int row{0};
        int cols{0};
        int rows{0};
    };

    /**
     * \brief Cover the occupied cells of \e grid by disjoint rectangles (greedy run merging).
     *
     * Each row is split into maximal runs of occupied cells; a run that repeats exactly (same first and
     * last column) in the next row extends the rectangle above it. The rectangles cover every occupied
     * cell exactly once and no free cell. Throws std::invalid_argument when the grid's size does not
     * match its cell vector.
     */
    std::vector<CellRectangle> mergeOccupiedCells(const OccupancyGridObstacle &grid);
} // namespace lastmile
