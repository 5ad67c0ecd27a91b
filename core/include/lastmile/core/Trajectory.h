#pragma once

#include <string>
#include <vector>

#include "lastmile/core/VehicleParams.h"

namespace lastmile
{
    /** \brief One row of the trajectory format: "t,x,y,theta,kappa,s,v,a". */
    struct TrajectorySample
    {
        double t{0.0};
        double x{0.0};
        double y{0.0};
        double theta{0.0};
        double kappa{0.0};
        double s{0.0};
        double v{0.0};
        double a{0.0};
    };

    using Trajectory = std::vector<TrajectorySample>;

    /** \brief Relative excess over a limit that snapToLimit() treats as rounding. */
    constexpr double LIMIT_ROUNDING_TOLERANCE = 1e-9;

    /**
     * \brief \e value, or +-\e limit when |value| exceeds \e limit >= 0 by at most LIMIT_ROUNDING_TOLERANCE
     * relative (a value computed on a limit, e.g. a curve ending on kmax or dv / dt of a full-acceleration
     * stretch, can overshoot it by rounding). A larger excess is returned unchanged, for checks to find.
     */
    double snapToLimit(double value, double limit);

    /**
     * \brief snapToLimit() on every row: kappa to max_curvature, a to max_accel, v to [-max_reverse_speed,
     * max_speed] (a forward-only vehicle's -0 rounding to 0); so that a strict checker of the written file
     * sees the limits the trajectory was built to.
     */
    void snapRoundingToLimits(Trajectory &trajectory, const VehicleParams &vehicle);

    /** \brief The exact header line of trajectory files. */
    extern const char *const TRAJECTORY_CSV_HEADER;

    /** \brief The trajectory as CSV text, numbers in shortest round-trip form. */
    std::string formatTrajectoryCsv(const Trajectory &trajectory);

    /** \brief Write the trajectory file atomically (no partial file on failure). \throws std::runtime_error */
    void writeTrajectoryCsv(const std::string &path, const Trajectory &trajectory);

    /** \brief Read a trajectory file. \throws std::runtime_error naming the file, line and reason */
    Trajectory readTrajectoryCsv(const std::string &path);

    /** \brief Parse trajectory file text; \e sourceName is used in messages. \throws std::runtime_error */
    Trajectory parseTrajectoryCsv(const std::string &text, const std::string &sourceName);
} // namespace lastmile
