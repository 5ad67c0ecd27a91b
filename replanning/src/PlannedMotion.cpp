#include "lastmile/replanning/PlannedMotion.h"

#include <algorithm>
#include <cmath>

namespace lastmile::replanning
{
    PlannedMotion::PlannedMotion(std::vector<CurveSegment> segments, std::vector<MotionKnot> knots)
        : segments_(std::move(segments)), knots_(std::move(knots))
    {
    }

    PlannedMotion PlannedMotion::fromTrajectory(std::vector<CurveSegment> segments, const Trajectory &rows, double s0)
    {
        std::vector<MotionKnot> knots;
        knots.reserve(rows.size());
        for (const TrajectorySample &r : rows)
        {
            if (!knots.empty() && !(r.t > knots.back().t))
                continue; // a repeated time would make a zero-length Hermite piece
            knots.push_back({r.t, s0 + r.s, std::max(0.0, r.v)});
        }
        return PlannedMotion(std::move(segments), std::move(knots));
    }

    PlannedMotion PlannedMotion::braking(const CarState &state, double decel, double dt) const
    {
        std::vector<MotionKnot> knots;
        const double tStop = state.v / decel;
        const int n = std::max(1, static_cast<int>(std::ceil(tStop / dt)));
        const double sMax = pathLength();
        for (int k = 0; k <= n; ++k)
        {
            const double tau = tStop * k / n;
            const double s = std::min(sMax, state.pathS + state.v * tau - 0.5 * decel * tau * tau);
            knots.push_back({state.t + tau, s, std::max(0.0, state.v - decel * tau)});
            if (n == 1 && tStop <= 0.0)
                break;
        }
        return PlannedMotion(segments_, std::move(knots));
    }

    double PlannedMotion::pathLength() const
    {
        return segments_.empty() ? 0.0 : segments_.back().start.s + segments_.back().curve.length();
    }

    CarState PlannedMotion::stateAt(double t) const
    {
        CarState out;
        out.t = t;
        if (knots_.empty() || segments_.empty())
            return out;
        double s = knots_.front().s, v = 0.0, a = 0.0;
        if (t < knots_.front().t)
        {
            // Held at the first knot until the motion begins: no acceleration yet.
            s = knots_.front().s;
            v = knots_.size() == 1 ? 0.0 : knots_.front().v;
        }
        else if (t >= knots_.back().t)
        {
            s = knots_.back().s;
        }
        else
        {
            // A knot's own time belongs to the piece that starts there (t == the first knot's time
            // included): the state at a knot carries the acceleration driven from then on.
            const auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                                             [](double time, const MotionKnot &k) { return time < k.t; });
            const MotionKnot &p = *(it - 1), &q = *it;
            const double h = q.t - p.t, u = (t - p.t) / h;
            // Cubic Hermite basis and its derivatives (s in metres, slopes v * h).
            const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
            const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
            s = h00 * p.s + h10 * h * p.v + h01 * q.s + h11 * h * q.v;
            const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1, d01 = -d00, d11 = 3 * u * u - 2 * u;
            v = (d00 * p.s + d01 * q.s) / h + d10 * p.v + d11 * q.v;
            const double e00 = 12 * u - 6, e10 = 6 * u - 4, e01 = -e00, e11 = 6 * u - 2;
            a = (e00 * p.s + e01 * q.s) / (h * h) + (e10 * p.v + e11 * q.v) / h;
            v = std::max(0.0, v);
            // Hermite rounding must never drive the car backwards or past the later knot.
            s = std::clamp(s, p.s, q.s);
        }
        const PathNode node = pathStateAt(segments_, s);
        out.pose = node.pose;
        out.kappa = node.kappa;
        out.pathS = s;
        out.v = v;
        out.a = a;
        return out;
    }
} // namespace lastmile::replanning
