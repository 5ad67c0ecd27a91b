#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace lastmile
{
    /** \brief A static disk. */
    struct DiskObstacle
    {
        Eigen::Vector2d centre{Eigen::Vector2d::Zero()};
        double radius{0.0};
    };

    /** \brief A simple polygon (convex or not, either orientation, at least 3 vertices). */
    struct PolygonObstacle
    {
        std::vector<Eigen::Vector2d> vertices;
    };

    /** \brief Small disks of one radius, e.g. lidar returns. */
    struct PointsObstacle
    {
        double radius{0.0};
        std::vector<Eigen::Vector2d> points;
    };

    /**
     * \brief An occupancy grid after thresholding (ROS map_server conventions).
     *
     * In the grid's own frame, cell (col, row) covers [col * resolution, (col + 1) * resolution] x
     * [row * resolution, (row + 1) * resolution]; row 0 is the bottom row of the map (the last row of
     * the PGM image). The grid frame sits at \e origin in the world, turned by \e yaw about it (ROS's
     * origin [x, y, yaw]): the grid point q is the world point origin + R(yaw) q.
     */
    struct OccupancyGridObstacle
    {
        std::string imagePath; ///< as resolved against the scenario file's folder (the map YAML's for "yaml")
        double resolution{0.05};
        Eigen::Vector2d origin{Eigen::Vector2d::Zero()};
        double occupiedThresh{0.65};
        bool negate{false};
        /** Whether the cells between ROS's free_thresh and occupied_thresh were made occupied ("unknown"). */
        bool unknownOccupied{false};
        int cols{0};
        int rows{0};
        std::vector<std::uint8_t> occupied; ///< rows * cols, row-major from the bottom row
        double yaw{0.0};                    ///< rad, rotation of the grid about \e origin

        bool isOccupied(int col, int row) const
        {
            return col >= 0 && row >= 0 && col < cols && row < rows &&
                   occupied[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
                            static_cast<std::size_t>(col)] != 0;
        }

        /** \brief The world point at (\e col, \e row) cells in the grid frame (cell corners at integers). */
        Eigen::Vector2d gridToWorld(double col, double row) const;
    };

    using StaticObstacle = std::variant<DiskObstacle, PolygonObstacle, PointsObstacle, OccupancyGridObstacle>;
} // namespace lastmile
