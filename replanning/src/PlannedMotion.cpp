#include "lastmile/replanning/PlannedMotion.h"

#include <algorithm>
#include <cmath>

namespace lastmile::replanning
{
    namespace
    {
        /** The index of the last segment whose start is at or before \e s (the first when none is). */
        std::size_t segmentIndexAt(const std::vector<CurveSegment> &segments, double s)
        {
            const auto next = std::upper_bound(segments.begin(), segments.end(), s,
                                               [](double x, const CurveSegment &seg) { return x < seg.start.s; });
            return next == segments.begin() ? 0 : static_cast<std::size_t>(next - segments.begin()) - 1;
        }
    } // namespace

    bool reversedAt(const std::vector<CurveSegment> &segments, double s)
    {
        return !segments.empty() && segments[segmentIndexAt(segments, s)].start.reverse;
    }

    double nextCuspOrEnd(const std::vector<CurveSegment> &segments, double s)
    {
        if (segments.empty())
            return 0.0;
        for (std::size_t j = segmentIndexAt(segments, s) + 1; j < segments.size(); ++j)
            if (segments[j].start.reverse != segments[j - 1].start.reverse && segments[j].start.s > s)
                return segments[j].start.s;
        return segments.back().start.s + segments.back().curve.length();
    }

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
            // The rows' v is signed (negative backwards); a knot keeps the rate of the distance driven.
            const double s = s0 + r.s;
            knots.push_back({r.t, s, r.v < 0.0 && reversedAt(segments, s) ? -r.v : std::max(0.0, r.v)});
        }
        return PlannedMotion(std::move(segments), std::move(knots));
    }

    PlannedMotion PlannedMotion::braking(const CarState &state, double decel, double dt) const
    {
        std::vector<MotionKnot> knots;
        const double speed = state.v < 0.0 ? -state.v : state.v;
        const double tStop = speed / decel;
        const int n = std::max(1, static_cast<int>(std::ceil(tStop / dt)));
        // Along the stretch the car is on: a cusp is a stop.
        const double sMax = nextCuspOrEnd(segments_, state.pathS);
        for (int k = 0; k <= n; ++k)
        {
            const double tau = tStop * k / n;
            const double s = std::min(sMax, state.pathS + speed * tau - 0.5 * decel * tau * tau);
            knots.push_back({state.t + tau, s, std::max(0.0, speed - decel * tau)});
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
        bool reversed = false;
        if (t < knots_.front().t)
        {
            // Held at the first knot until the motion begins: no acceleration yet.
            s = knots_.front().s;
            v = knots_.size() == 1 ? 0.0 : knots_.front().v;
            reversed = v > 0.0 && reversedAt(segments_, s);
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
            // A piece lies on one stretch (the timing's rows include every node); its middle says which.
            reversed = q.s > p.s && reversedAt(segments_, 0.5 * (p.s + q.s));
        }
        const PathNode node = pathStateAt(segments_, s);
        out.pose = node.pose;
        out.kappa = node.kappa;
        out.pathS = s;
        out.v = reversed ? -v : v;
        out.a = reversed ? -a : a;
        return out;
    }
} // namespace lastmile::replanning
