#include "lastmile/core/GridRectangles.h"

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace lastmile
{
    std::vector<CellRectangle> mergeOccupiedCells(const OccupancyGridObstacle &grid)
    {
        if (grid.cols < 0 || grid.rows < 0 ||
            grid.occupied.size() != static_cast<std::size_t>(grid.cols) * static_cast<std::size_t>(grid.rows))
            throw std::invalid_argument("occupancy grid of " + std::to_string(grid.cols) + " x " +
                                        std::to_string(grid.rows) + " cells has " +
                                        std::to_string(grid.occupied.size()) + " cell values");
        std::vector<CellRectangle> done;
        // Rectangles still growing upwards, keyed by their run [first column, end column).
        std::map<std::pair<int, int>, CellRectangle> open;
        for (int row = 0; row <= grid.rows; ++row)
        {
            std::map<std::pair<int, int>, CellRectangle> next;
            int col = 0;
            while (row < grid.rows && col < grid.cols)
            {
                if (!grid.isOccupied(col, row))
                {
                    ++col;
                    continue;
                }
                const int first = col;
                while (col < grid.cols && grid.isOccupied(col, row))
                    ++col;
                const auto key = std::make_pair(first, col);
                auto it = open.find(key);
                if (it != open.end())
                {
                    CellRectangle grown = it->second;
                    ++grown.rows;
                    next.emplace(key, grown);
                    open.erase(it);
                }
                else
                    next.emplace(key, CellRectangle{first, row, col - first, 1});
            }
            for (const auto &entry : open)
                done.push_back(entry.second);
            open = std::move(next);
        }
        return done;
    }
} // namespace lastmile
