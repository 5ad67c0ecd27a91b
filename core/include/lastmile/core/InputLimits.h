#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace lastmile
{
    /*
     * Plausible ranges of what lastmile reads (docs/formats.md, "Input limits"). Every file within them
     * is read, planned and written in bounded time and memory; outside them a reader says which key is
     * out of range instead of running for minutes or failing deep inside with no file or key named.
     */

    /** \brief Largest scenario JSON file, bytes. */
    constexpr std::size_t MAX_SCENARIO_FILE_BYTES = 16u << 20;
    /** \brief Largest ROS map YAML file, bytes (map_saver writes about 150). */
    constexpr std::size_t MAX_MAP_YAML_FILE_BYTES = 64u << 10;
    /** \brief Largest PGM file, bytes (an ASCII P2 of the largest image with comments fits). */
    constexpr std::size_t MAX_PGM_FILE_BYTES = 128u << 20;
    /** \brief Largest curve table file, bytes (the default table is about 0.7 MB). */
    constexpr std::size_t MAX_CURVE_TABLE_FILE_BYTES = 64u << 20;
    /** \brief Largest trajectory CSV file, bytes. */
    constexpr std::size_t MAX_TRAJECTORY_FILE_BYTES = 256u << 20;

    /** \brief An accepted closed interval [min, max] of one kind of value, with its unit for messages. */
    struct ValueRange
    {
        double min;
        double max;
        const char *unit;

        bool contains(double v) const { return v >= min && v <= max; }
        /** \brief "must be in [min, max] unit (got v)". */
        std::string violation(double v) const;
    };

    constexpr ValueRange VEHICLE_LENGTH_RANGE{0.1, 30.0, "m"};
    constexpr ValueRange VEHICLE_WIDTH_RANGE{0.1, 10.0, "m"};
    constexpr ValueRange MAX_CURVATURE_RANGE{1e-3, 100.0, "1/m"};
    /** \brief max_curvature times length: how sharply the car turns for its size (the default car: 1). */
    constexpr ValueRange CURVATURE_LENGTH_PRODUCT_RANGE{0.01, 10.0, ""};
    constexpr ValueRange MAX_CURVATURE_RATE_RANGE{1e-4, 1e4, "1/m^2"};
    constexpr ValueRange MAX_SPEED_RANGE{0.1, 50.0, "m/s"};
    constexpr ValueRange MAX_ACCEL_RANGE{0.01, 20.0, "m/s^2"};
    /** \brief A positive max_reverse_speed (0 means forward only). */
    constexpr ValueRange MAX_REVERSE_SPEED_RANGE{0.1, 50.0, "m/s"};
    /** \brief Every x or y in a scenario (bounds, obstacles, start, goal, waypoints, grid origin), m. */
    constexpr ValueRange COORDINATE_RANGE{-1e6, 1e6, "m"};
    /** \brief Width and height of bounds, m. */
    constexpr ValueRange BOUNDS_EXTENT_RANGE{0.0, 2000.0, "m"};
    /** \brief Obstacle radii and box sizes, m. */
    constexpr ValueRange OBSTACLE_SIZE_RANGE{0.0, 2000.0, "m"};
    /** \brief Occupancy grid resolution, m. */
    constexpr ValueRange GRID_RESOLUTION_RANGE{1e-3, 100.0, "m"};
    /** \brief Waypoint times, s. */
    constexpr ValueRange WAYPOINT_TIME_RANGE{-1e6, 1e6, "s"};
    constexpr ValueRange TIME_LIMIT_RANGE{0.0, 3600.0, "s"};
    constexpr ValueRange SENSING_RATE_RANGE{0.1, 1000.0, "Hz"};
    constexpr ValueRange POSITION_NOISE_RANGE{0.0, 100.0, "m"};

    /** \brief Vertices of one polygon (the simplicity check is quadratic in it). */
    constexpr std::size_t MAX_POLYGON_VERTICES = 5000;
    /** \brief Vertices of all polygons of a scenario together. */
    constexpr std::size_t MAX_TOTAL_POLYGON_VERTICES = 20000;
    /** \brief Points of all points obstacles of a scenario together. */
    constexpr std::size_t MAX_TOTAL_POINTS = 200000;
    /** \brief Moving obstacles of a scenario. */
    constexpr std::size_t MAX_MOVING_OBSTACLES = 1000;
    /** \brief Waypoints of all moving obstacles of a scenario together. */
    constexpr std::size_t MAX_TOTAL_WAYPOINTS = 100000;
    /** \brief Pixels of one occupancy grid image (4096 x 4096). */
    constexpr long long MAX_GRID_PIXELS = 4096LL * 4096LL;
    /** \brief Occupied cells of all occupancy grids of a scenario together. */
    constexpr std::size_t MAX_TOTAL_OCCUPIED_CELLS = 1000000;

    /** \brief A file that cannot be read: what() is "cannot read '<path>': <reason>". */
    class InputFileError : public std::runtime_error
    {
    public:
        enum class Kind
        {
            Unreadable,  ///< missing, not readable, or a read error
            IsDirectory, ///< a folder, not a file
            TooLarge,    ///< more bytes than the limit for its kind of file
        };

        InputFileError(Kind kind, const std::string &path, std::string reason);
        Kind kind() const { return kind_; }
        /** \brief Why, without the path ("it is a directory", "larger than ..."). */
        const std::string &reason() const { return reason_; }

    private:
        Kind kind_;
        std::string reason_;
    };

    /**
     * \brief The whole file, reading at most \e maxBytes (so that /dev/zero or a mistaken multi-GB file
     * fails at once). \e what names the kind of file in the message ("scenario file").
     * \throws InputFileError naming the path and the reason (missing, a directory, too large)
     */
    std::string readInputFile(const std::string &path, std::size_t maxBytes, const char *what);
} // namespace lastmile
