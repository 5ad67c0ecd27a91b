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

        /**
         * A sorted list of at most 4 disjoint intervals on the stack (the search calls this thousands of
         * times); plain doubles, not TimeInterval, so that nothing is zeroed before it is written.
         */
        struct SmallIntervals
        {
            double lo[4], hi[4];
            int count{0};

            void push(double a, double b)
            {
                lo[count] = a;
                hi[count] = b;
                ++count;
            }
        };

        /** Where 6 ds x^2 - 2 b x + k <= 0 (below == true) or >= 0 (below == false), for x >= 0. */
        inline void quadraticSet(double ds, double b, double k, bool below, SmallIntervals &out)
        {
            out.count = 0;
            const double A = 6.0 * ds;
            const double disc = b * b - A * k; // quarter discriminant of A x^2 - 2 b x + k
            if (disc < 0.0)
            {
                if (!below)
                    out.push(0.0, INF);
                return;
            }
            const double sq = std::sqrt(disc);
            const double r1 = (b + sq) / A;
            if (below)
            {
                // max(0, (b - sq) / A) is 0 whenever b - sq <= 0 (A > 0): the division is skipped then (for
                // the search's b >= 0 and k < 0, always), the value is the same.
                if (r1 >= 0.0)
                    out.push(b - sq <= 0.0 ? 0.0 : std::max(0.0, (b - sq) / A), r1);
                return;
            }
            const double r0 = (b - sq) / A;
            if (r0 > 0.0)
                out.push(0.0, r0);
            out.push(std::max(0.0, r1), INF);
        }

        /** intersectIntervals() on SmallIntervals: a list of <= 3 pieces cut by one of <= 2 stays <= 4. */
        inline void intersect(const SmallIntervals &a, const SmallIntervals &b, SmallIntervals &out)
        {
            out.count = 0;
            int i = 0, j = 0;
            while (i < a.count && j < b.count && out.count < 4)
            {
                const double lo = std::max(a.lo[i], b.lo[j]);
                const double hi = std::min(a.hi[i], b.hi[j]);
                if (lo <= hi)
                    out.push(lo, hi);
                if (a.hi[i] < b.hi[j])
                    ++i;
                else
                    ++j;
            }
        }
    } // namespace

    int feasibleDurations(double ds, double v0, double v1, const MotionLimits &limits,
                          TimeInterval out[MAX_DURATION_INTERVALS])
    {
        const double vmax = limits.maxSpeed, amax = limits.maxAccel;
        if (!(ds > 0.0) || v0 < 0.0 || v1 < 0.0 || v0 > vmax || v1 > vmax)
            return 0;
        const double sigma = v0 + v1;
        // In x = 1/dt: c = 3 ds x - sigma in [0, vmax].
        SmallIntervals x, next;
        x.push(sigma / (3.0 * ds), (vmax + sigma) / (3.0 * ds));
        const double B = 2.0 * v0 + v1; // a_start = 2x (3 ds x - B)
        const double C = v0 + 2.0 * v1; // a_end = 2x (C - 3 ds x)
        // The four acceleration bounds' sets first: their square roots and divisions do not depend on each
        // other, so they overlap (they are needed anyway for any target the search reaches), then the cuts.
        SmallIntervals startBelow, endBelow, startAbove, endAbove;
        quadraticSet(ds, B, -amax, true, startBelow);
        quadraticSet(ds, C, -amax, true, endBelow);
        quadraticSet(ds, B, amax, false, startAbove);
        quadraticSet(ds, C, amax, false, endAbove);
        intersect(x, startBelow, next);
        intersect(next, endBelow, x);
        intersect(x, startAbove, next);
        intersect(next, endAbove, x);
        int count = 0;
        for (int k = x.count; k-- > 0;)
        {
            if (x.hi[k] <= 0.0 || count == MAX_DURATION_INTERVALS)
                continue;
            out[count++] = {1.0 / x.hi[k], x.lo[k] > 0.0 ? 1.0 / x.lo[k] : INF};
        }
        return count;
    }

    IntervalList feasibleDurations(double ds, double v0, double v1, const MotionLimits &limits)
    {
        TimeInterval buffer[MAX_DURATION_INTERVALS];
        const int count = feasibleDurations(ds, v0, v1, limits, buffer);
        return IntervalList(buffer, buffer + count);
    }

    TimeInterval reachableEndSpeeds(double ds, double v0, const MotionLimits &limits)
    {
        // Constant acceleration is one of the allowed motions and is the extreme one for speed change.
        const double lo2 = v0 * v0 - 2.0 * limits.maxAccel * ds;
        const double hi2 = v0 * v0 + 2.0 * limits.maxAccel * ds;
        return {lo2 > 0.0 ? std::sqrt(lo2) : 0.0, std::min(limits.maxSpeed, std::sqrt(hi2))};
    }
} // namespace lastmile::timing
