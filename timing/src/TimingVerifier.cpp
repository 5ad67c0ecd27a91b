#include "lastmile/timing/TimingVerifier.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lastmile/core/Pose2.h"

namespace lastmile::timing
{
    TimingCheck verifyTiming(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v,
                             double tolerance)
    {
        TimingCheck check;
        const std::size_t n = data.nodeCount();
        // The reason string is built only for the first violation: verification runs twice per plan()
        // over 65 samples per segment, and a string per check dominated its time.
        auto fail = [&](double amount, const char *what, const char *where = "", std::size_t index = 0)
        {
            check.maxViolation = std::max(check.maxViolation, amount);
            if (amount > tolerance && check.reason.empty())
                check.reason = std::string(what) + (*where ? where + std::to_string(index) : std::string());
        };
        if (t.size() != n || v.size() != n)
        {
            check.reason = "timestamps or speeds do not match the node count";
            check.maxViolation = INFINITY;
            return check;
        }
        for (std::size_t i = 0; i < n; ++i)
            if (!std::isfinite(t[i]) || !std::isfinite(v[i]))
            {
                check.reason = "non-finite timestamp or speed at node " + std::to_string(i);
                check.maxViolation = INFINITY;
                return check;
            }
        const double amax = data.limits.maxAccel;
        const char *const onSegment = " on segment ";
        fail(std::abs(v[0] - data.startSpeed), "first speed is not the start speed");
        // t_0 is the departure: the start time, or later for a car at rest that stands at the start pose
        // meanwhile, which must then be safe over [startTime, t_0] (inside one of its safe intervals).
        fail(data.startTime - t[0], "departure before the start time");
        if (t[0] > data.startTime)
        {
            fail(data.startSpeed == 0.0 ? 0.0 : INFINITY, "a moving car waits at the start");
            double inside = INFINITY;
            for (const TimeInterval &J : data.startPoseSafe)
                inside = std::min(inside, std::max({0.0, J.begin - data.startTime, t[0] - J.end}));
            fail(inside, "the wait at the start leaves the start pose's safe intervals");
        }
        fail(std::abs(v[n - 1]), "the car does not arrive at rest");
        for (std::size_t k = 1; k + 1 < n; ++k)
            if (data.isCusp(k))
                fail(std::abs(v[k]), "the car does not stop at the cusp", " at node ", k);
        fail(t[n - 1] - data.horizonEnd, "arrival after the horizon");
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            // The motion lasts dt after the node's dwell (a cusp's standstill; 0 elsewhere).
            const double dt = t[i + 1] - t[i] - data.dwell(i);
            if (!(dt > 0.0))
            {
                fail(INFINITY, "timestamps not strictly increasing (or a cusp's dwell not kept)", onSegment, i);
                continue;
            }
            const double vmax = data.maxSpeed(i); // the segment's (its direction's, or its own where lower)
            double inside = INFINITY;             // distance by which [t_i, t_{i+1}] sticks out of the best interval
            for (const TimeInterval &J : data.segmentSafe[i])
                inside = std::min(inside, std::max({0.0, J.begin - t[i], t[i + 1] - J.end}));
            fail(inside, "segment time span leaves its safe intervals", onSegment, i);
            fail(std::max(-v[i], v[i] - vmax), "node speed out of range", " at node ", i);
            fail(v[i + 1] - vmax, "node speed above the previous segment's limit", " at node ", i + 1);
            // The speed is a quadratic Bezier in time with control values v_i, c, v_{i+1} (inside their range)
            // and the acceleration is linear in time: their end values bound the whole segment exactly.
            const SegmentMotion m = segmentMotion(data, i, t, v);
            const double c = m.controlSpeed();
            fail(std::max(-c, c - vmax), "control speed out of range", onSegment, i);
            fail(std::abs(m.startAcceleration()) - amax, "start acceleration beyond the limit", onSegment, i);
            fail(std::abs(m.endAcceleration()) - amax, "end acceleration beyond the limit", onSegment, i);
        }
        check.ok = check.reason.empty();
        return check;
    }

    TimingCheck verifyTrajectory(const lastmile::Trajectory &rows, const VehicleParams &vehicle,
                                 const TrajectoryCheckOptions &options)
    {
        TimingCheck check;
        const double tol = options.tolerance;
        auto fail = [&](double amount, double allowed, const char *what, std::size_t row)
        {
            check.maxViolation = std::max(check.maxViolation, amount - allowed);
            if (amount > allowed && check.reason.empty())
                check.reason = std::string(what) + " at row " + std::to_string(row);
        };
        for (std::size_t k = 0; k < rows.size(); ++k)
        {
            const lastmile::TrajectorySample &b = rows[k];
            fail(std::max(b.v - vehicle.maxSpeed, -b.v - vehicle.maxReverseSpeed), tol, "speed out of range", k);
            fail(std::abs(b.a), vehicle.maxAccel + tol, "acceleration beyond the limit", k);
            if (k == 0)
                continue;
            const lastmile::TrajectorySample &a = rows[k - 1];
            const double dt = b.t - a.t, ds = b.s - a.s;
            fail(dt > 0.0 ? 0.0 : INFINITY, 0.0, "t not strictly increasing", k);
            fail(dt, options.timeStep + tol, "rows too far apart in time", k);
            fail(-ds, 0.0, "s decreases", k);
            fail(ds, options.distanceStep + tol, "rows too far apart in arc length", k);
            fail(a.v * b.v < 0.0 ? INFINITY : 0.0, 0.0, "the speed changes sign without stopping", k);
            // Driven forward the heading turns by +kappa ds, backwards by -kappa ds (dtheta/dt = v kappa).
            const double direction = a.v + b.v < 0.0 ? -1.0 : 1.0;
            const double turn = 0.5 * (a.kappa + b.kappa) * direction * ds;
            fail(std::abs(angleDifference(b.theta, a.theta) - turn), options.headingTolerance,
                 "the heading does not turn by v kappa", k);
            if (a.v == 0.0 && b.v == 0.0 && ds == 0.0)
                fail(std::abs(b.kappa - a.kappa), tol, "the curvature changes while the car stands", k);
        }
        check.ok = check.reason.empty();
        return check;
    }
} // namespace lastmile::timing
