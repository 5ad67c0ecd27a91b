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
     * Cell (col, row) covers [origin.x + col * resolution, origin.x + (col + 1) * resolution] x
     * [origin.y + row * resolution, ...]; row 0 is the bottom row of the map (the last row of the
     * PGM image).
     */
    struct OccupancyGridObstacle
    {
        std::string imagePath; ///< as resolved against the scenario file's folder
        double resolution{0.05};
        Eigen::Vector2d origin{Eigen::Vector2d::Zero()};
        double occupiedThresh{0.65};
        bool negate{false};
        int cols{0};
        int rows{0};
        std::vector<std::uint8_t> occupied; ///< rows * cols, row-major from the bottom row

        bool isOccupied(int col, int row) const
        {
            return col >= 0 && row >= 0 && col < cols && row < rows &&
                   occupied[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
                            static_cast<std::size_t>(col)] != 0;
        }
    };

    using StaticObstacle = std::variant<DiskObstacle, PolygonObstacle, PointsObstacle, OccupancyGridObstacle>;
} // namespace lastmile
