// The trajectory CSV reader on arbitrary text: rows of finite numbers or std::runtime_error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "lastmile/core/Trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try
    {
        const lastmile::Trajectory t =
            lastmile::parseTrajectoryCsv(std::string(reinterpret_cast<const char *>(data), size), "fuzz.csv");
        for (const lastmile::TrajectorySample &r : t)
            for (double v : {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a})
                if (!std::isfinite(v))
                    __builtin_trap(); // every accepted number is finite
    }
    catch (const std::runtime_error &)
    {
    }
    return 0;
}
