#include "lastmile/ompl_ext/curves/CurveLibraryConfig.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lastmile
{
    namespace
    {
        constexpr double PI = 3.14159265358979323846;
        /** Grid sizes are stored in one byte per entry in the file. */
        constexpr int MAX_GRID_COUNT = 255;

        void fail(const std::string &field, const std::string &reason)
        {
            throw std::invalid_argument("curve library config: " + field + " " + reason);
        }

        void requireCount(int count, const char *field)
        {
            if (count < 1 || count > MAX_GRID_COUNT)
                fail(field, "must be in [1, " + std::to_string(MAX_GRID_COUNT) + "], got " + std::to_string(count));
        }
    } // namespace

    CurveLibraryConfig CurveLibraryConfig::defaultsFor(const VehicleParams &vehicle)
    {
        CurveLibraryConfig c;
        c.minRadius = vehicle.length / 4.0;
        c.maxRadius = 3.0 * vehicle.length / 4.0;
        c.maxLength = vehicle.length;
        return c;
    }

    void CurveLibraryConfig::validate() const
    {
        const auto finite = [](double v) { return std::isfinite(v); };
        if (!finite(minRadius) || !(minRadius > 0.0))
            fail("minRadius", "must be a positive number");
        if (!finite(maxRadius) || maxRadius < minRadius)
            fail("maxRadius", "must be a number >= minRadius");
        requireCount(radiusCount, "radiusCount");
        requireCount(azimuthCount, "azimuthCount");
        if (!finite(headingSpread) || headingSpread < 0.0 || headingSpread > PI / 2)
            fail("headingSpread", "must be in [0, pi/2]");
        requireCount(headingCount, "headingCount");
        requireCount(curvatureLevelCount, "curvatureLevelCount");
        if (curvatureLevelCount % 2 == 0)
            fail("curvatureLevelCount", "must be odd so that 0 is a level, got " + std::to_string(curvatureLevelCount));
        if (!finite(curvatureChangeMargin) || !(curvatureChangeMargin > 0.0) || curvatureChangeMargin > 1.0)
            fail("curvatureChangeMargin", "must be in (0, 1]");
        if (!finite(maxLength) || !(maxLength > 0.0))
            fail("maxLength", "must be a positive number");
        if (maxLength <= minRadius)
            fail("maxLength", "must exceed minRadius (no curve is shorter than its chord)");
    }

    bool CurveLibraryConfig::operator==(const CurveLibraryConfig &o) const
    {
        return minRadius == o.minRadius && maxRadius == o.maxRadius && radiusCount == o.radiusCount &&
               azimuthCount == o.azimuthCount && curvatureChangeMargin == o.curvatureChangeMargin &&
               headingSpread == o.headingSpread && headingCount == o.headingCount &&
               curvatureLevelCount == o.curvatureLevelCount && maxLength == o.maxLength;
    }
} // namespace lastmile
