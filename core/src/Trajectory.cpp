#include "lastmile/core/Trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "lastmile/core/FileUtil.h"
#include "lastmile/core/InputLimits.h"

namespace lastmile
{
    const char *const TRAJECTORY_CSV_HEADER = "t,x,y,theta,kappa,s,v,a";

    double snapToLimit(double value, double limit)
    {
        const double excess = std::abs(value) - limit;
        return excess > 0.0 && excess <= LIMIT_ROUNDING_TOLERANCE * std::max(limit, 1.0) ? std::copysign(limit, value)
                                                                                         : value;
    }

    void snapRoundingToLimits(Trajectory &trajectory, const VehicleParams &vehicle)
    {
        for (TrajectorySample &row : trajectory)
        {
            row.kappa = snapToLimit(row.kappa, vehicle.maxCurvature);
            row.a = snapToLimit(row.a, vehicle.maxAccel);
            row.v = row.v < 0.0 ? snapToLimit(row.v, vehicle.maxReverseSpeed) : snapToLimit(row.v, vehicle.maxSpeed);
        }
    }

    std::string formatTrajectoryCsv(const Trajectory &trajectory)
    {
        std::string out = TRAJECTORY_CSV_HEADER;
        out += '\n';
        for (const TrajectorySample &r : trajectory)
        {
            const double fields[] = {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a};
            for (std::size_t i = 0; i < 8; ++i)
            {
                if (i > 0)
                    out += ',';
                out += formatRoundTrip(fields[i]);
            }
            out += '\n';
        }
        return out;
    }

    void writeTrajectoryCsv(const std::string &path, const Trajectory &trajectory)
    {
        for (const TrajectorySample &r : trajectory)
            for (double v : {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a})
                if (!std::isfinite(v))
                    throw std::runtime_error("cannot write '" + path + "': trajectory holds a non-finite number");
        writeFileAtomically(path, formatTrajectoryCsv(trajectory));
    }

    Trajectory readTrajectoryCsv(const std::string &path)
    {
        return parseTrajectoryCsv(readInputFile(path, MAX_TRAJECTORY_FILE_BYTES, "trajectory file"), path);
    }

    Trajectory parseTrajectoryCsv(const std::string &text, const std::string &path)
    {
        std::istringstream in(text);
        std::string line;
        if (!std::getline(in, line) || line != TRAJECTORY_CSV_HEADER)
            throw std::runtime_error(path + ":1: header must be exactly '" + std::string(TRAJECTORY_CSV_HEADER) + "'");
        Trajectory traj;
        int lineNo = 1;
        while (std::getline(in, line))
        {
            ++lineNo;
            if (line.empty())
                continue;
            double v[8];
            const char *p = line.c_str();
            for (int i = 0; i < 8; ++i)
            {
                char *end = nullptr;
                v[i] = std::strtod(p, &end);
                if (end == p || !std::isfinite(v[i]) || (i < 7 && *end != ',') || (i == 7 && *end != '\0'))
                    throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": expected 8 finite numbers");
                p = end + 1;
            }
            traj.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
        }
        return traj;
    }
} // namespace lastmile
