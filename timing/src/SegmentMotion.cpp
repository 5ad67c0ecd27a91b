#include "lastmile/timing/SegmentMotion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lastmile::timing
{
    double SegmentMotion::distanceAt(double tau) const
    {
        const double u = std::clamp(tau / dt, 0.0, 1.0);
        const double p1 = v0 * dt / 3.0, p2 = ds - v1 * dt / 3.0;
        const double w = 1.0 - u;
        return 3.0 * w * w * u * p1 + 3.0 * w * u * u * p2 + u * u * u * ds;
    }

    double SegmentMotion::speedAt(double tau) const
    {
        const double u = std::clamp(tau / dt, 0.0, 1.0);
        const double w = 1.0 - u;
        return w * w * v0 + 2.0 * w * u * controlSpeed() + u * u * v1;
    }

    double SegmentMotion::accelerationAt(double tau) const
    {
        const double u = std::clamp(tau / dt, 0.0, 1.0);
        return (1.0 - u) * startAcceleration() + u * endAcceleration();
    }

    double SegmentMotion::limitViolation(const MotionLimits &limits) const
    {
        const double c = controlSpeed();
        double worst = -std::numeric_limits<double>::infinity();
        for (double v : {v0, c, v1})
            worst = std::max({worst, -v, v - limits.maxSpeed});
        worst = std::max(
            {worst, std::abs(startAcceleration()) - limits.maxAccel, std::abs(endAcceleration()) - limits.maxAccel});
        return worst;
    }

    namespace
    {
        const double INF = std::numeric_limits<double>::infinity();

        /** Where 6 ds x^2 - 2 b x + k <= 0 (below == true) or >= 0 (below == false), for x >= 0. */
        IntervalList quadraticSet(double ds, double b, double k, bool below)
        {
            const double A = 6.0 * ds;
            const double disc = b * b - A * k; // quarter discriminant of A x^2 - 2 b x + k
            if (disc < 0.0)
                return below ? IntervalList{} : IntervalList{{0.0, INF}};
            const double sq = std::sqrt(disc);
            const double r0 = (b - sq) / A, r1 = (b + sq) / A;
            if (below)
                return r1 < 0.0 ? IntervalList{} : IntervalList{{std::max(0.0, r0), r1}};
            IntervalList out;
            if (r0 > 0.0)
                out.push_back({0.0, r0});
            out.push_back({std::max(0.0, r1), INF});
            return out;
        }
    } // namespace

    IntervalList feasibleDurations(double ds, double v0, double v1, const MotionLimits &limits)
    {
        const double vmax = limits.maxSpeed, amax = limits.maxAccel;
        if (!(ds > 0.0) || v0 < 0.0 || v1 < 0.0 || v0 > vmax || v1 > vmax)
            return {};
        const double sigma = v0 + v1;
        // In x = 1/dt: c = 3 ds x - sigma in [0, vmax].
        IntervalList x{{sigma / (3.0 * ds), (vmax + sigma) / (3.0 * ds)}};
        const double B = 2.0 * v0 + v1; // a_start = 2x (3 ds x - B)
        const double C = v0 + 2.0 * v1; // a_end = 2x (C - 3 ds x)
        x = intersectIntervals(x, quadraticSet(ds, B, -amax, true));
        x = intersectIntervals(x, quadraticSet(ds, B, amax, false));
        x = intersectIntervals(x, quadraticSet(ds, C, amax, false));
        x = intersectIntervals(x, quadraticSet(ds, C, -amax, true));
        IntervalList dt;
        for (auto it = x.rbegin(); it != x.rend(); ++it)
        {
            if (it->end <= 0.0)
                continue;
            dt.push_back({1.0 / it->end, it->begin > 0.0 ? 1.0 / it->begin : INF});
        }
        return dt;
    }

    TimeInterval reachableEndSpeeds(double ds, double v0, const MotionLimits &limits)
    {
        // Constant acceleration is one of the allowed motions and is the extreme one for speed change.
        const double lo2 = v0 * v0 - 2.0 * limits.maxAccel * ds;
        const double hi2 = v0 * v0 + 2.0 * limits.maxAccel * ds;
        return {lo2 > 0.0 ? std::sqrt(lo2) : 0.0, std::min(limits.maxSpeed, std::sqrt(hi2))};
    }
} // namespace lastmile::timing
