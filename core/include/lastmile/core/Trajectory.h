#pragma once

#include <string>
#include <vector>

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

    /** \brief The exact header line of trajectory files. */
    extern const char *const TRAJECTORY_CSV_HEADER;

    /** \brief The trajectory as CSV text, numbers in shortest round-trip form. */
    std::string formatTrajectoryCsv(const Trajectory &trajectory);

    /** \brief Write the trajectory file atomically (no partial file on failure). \throws std::runtime_error */
    void writeTrajectoryCsv(const std::string &path, const Trajectory &trajectory);

    /** \brief Read a trajectory file. \throws std::runtime_error naming the file, line and reason */
    Trajectory readTrajectoryCsv(const std::string &path);
} // namespace lastmile
