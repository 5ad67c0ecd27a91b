#include "lastmile/timing/SafeIntervalCalculator.h"

#include <algorithm>
#include <cmath>

#include "LinearPathNode.h"

namespace lastmile::timing
{
    namespace
    {
        /** Pose on a motion piece at time t: position linear, heading linear the short way. */
        Pose2 interpolatePiece(const MotionSegment &piece, double t)
        {
            const double u = piece.t1 > piece.t0 ? (t - piece.t0) / (piece.t1 - piece.t0) : 0.0;
            return {piece.pose0.x + u * (piece.pose1.x - piece.pose0.x),
                    piece.pose0.y + u * (piece.pose1.y - piece.pose0.y),
                    piece.pose0.theta + u * angleDifference(piece.pose1.theta, piece.pose0.theta)};
        }

        Eigen::Vector2d offsetCentre(const Pose2 &p, double d)
        {
            return {p.x + d * std::cos(p.theta), p.y + d * std::sin(p.theta)};
        }

        /**
         * Appends \e i to \e out, or joins it to the last entry when the two overlap or touch: the union is
         * the same (mergeIntervals() joins them all the same), and a bisection's leaves, which come in
         * time order, take one entry instead of dozens.
         */
        void appendContact(IntervalList &out, const TimeInterval &i)
        {
            if (!out.empty() && i.begin <= out.back().end && out.back().begin <= i.end)
                out.back() = {std::min(out.back().begin, i.begin), std::max(out.back().end, i.end)};
            else
                out.push_back(i);
        }

        /**
         * How far an offset circle of unit offset leaves the chord between its end positions while the
         * heading turns by 2 h: (1 - cos(h)) + (h - sin(h)) (radial and tangential parts bounded
         * separately); times |d| for an offset d.
         */
        double windowArcBound(double h)
        {
            return h == 0.0 ? 0.0 : (1.0 - std::cos(h)) + (h - std::sin(h));
        }

        /**
         * Times in [wa, wb] at which the point moving linearly from c0 (at wa) to c1 (at wb) is within
         * distance D of q: the roots of a quadratic. Empty interval (end < begin) when none.
         */
        TimeInterval quadraticContact(const Eigen::Vector2d &q, const Eigen::Vector2d &c0, const Eigen::Vector2d &c1,
                                      double wa, double wb, double D)
        {
            const TimeInterval none{1.0, 0.0};
            if (D < 0.0)
                return none;
            const double T = wb - wa;
            const Eigen::Vector2d d0 = c0 - q;
            const double C = d0.squaredNorm() - D * D;
            if (!(T > 0.0))
                return C <= 0.0 ? TimeInterval{wa, wb} : none;
            Eigen::Vector2d w = (c1 - c0) / T;
            double scale = 1.0; // roots are times, or fractions of the piece (below) to be scaled by T
            if (!std::isfinite(w.squaredNorm()))
            {
                // A piece of a few ulps of duration (waypoints 1e-300 s apart): the speed's square
                // overflows, so solve in the fraction u = (t - wa) / T instead.
                w = c1 - c0;
                scale = T;
            }
            const double A = w.squaredNorm();
            const double B = d0.dot(w);
            if (A <= 1e-18)
                return C <= 0.0 ? TimeInterval{wa, wb} : none;
            const double disc = B * B - A * C;
            if (disc < 0.0)
                return none;
            const double sq = std::sqrt(disc);
            // Pad the roots outward by a few ulps-worth so rounding never shortens a collision.
            const double pad = 1e-9 * (1.0 + T);
            const double r0 = (-B - sq) / A * scale - pad, r1 = (-B + sq) / A * scale + pad;
            const double lo = std::max(0.0, r0), hi = std::min(T, r1);
            if (lo > hi)
                return none;
            return {wa + lo, wa + hi};
        }

        /** A window [a, b] of an obstacle piece with its offset circle's centres and uncertainty radii at both ends. */
        struct ContactWindow
        {
            double a, b;
            Eigen::Vector2d ca, cb;
            double ra, rb;
        };

        /** One covering circle of an obstacle (offset \e d along its heading) on one motion piece. */
        class OffsetCircleMotion
        {
        public:
            OffsetCircleMotion(const ObstaclePrediction &obstacle, const MotionSegment &piece, double d)
                : obstacle_(obstacle), piece_(piece), d_(d), uncertain_(obstacle.hasUncertainty()),
                  turn_(angleDifference(piece.pose1.theta, piece.pose0.theta)), duration_(piece.t1 - piece.t0),
                  cos0_(std::cos(piece.pose0.theta)), sin0_(std::sin(piece.pose0.theta))
            {
            }

            /** The circle's centre at t; on a piece that does not turn every pose has the start's heading. */
            Eigen::Vector2d centreAt(double t) const
            {
                const Pose2 p = interpolatePiece(piece_, t);
                return turn_ == 0.0 ? Eigen::Vector2d(p.x + d_ * cos0_, p.y + d_ * sin0_) : offsetCentre(p, d_);
            }

            double radiusAt(double t) const { return uncertain_ ? obstacle_.uncertaintyRadius(t) : 0.0; }

            ContactWindow window(double a, double b) const
            {
                return {a, b, centreAt(a), centreAt(b), radiusAt(a), radiusAt(b)};
            }

            /** How far the circle may leave the chord of window [a, b]: half the turn over it. */
            double arcAllowance(double a, double b) const
            {
                return std::abs(d_) *
                       windowArcBound(duration_ > 0.0 ? 0.5 * std::abs(turn_) * (b - a) / duration_ : 0.0);
            }

        private:
            const ObstaclePrediction &obstacle_;
            const MotionSegment &piece_;
            double d_;
            bool uncertain_;
            double turn_, duration_;
            double cos0_, sin0_;
        };

        /**
         * Depth-first bisection of \e whole for a probe circle at \e q of combined radius \e reach: each
         * window is tested with its largest allowance (over-approximation) and its smallest (under);
         * where they agree within \e tol, or the window is that short, the over-approximation is kept.
         * A split computes centre and radius at the midpoint only; its halves take the rest from the window.
         */
        void bisectContact(const OffsetCircleMotion &circle, const ContactWindow &whole, const Eigen::Vector2d &q,
                           double reach, double tol, std::vector<ContactWindow> &stack, IntervalList &out)
        {
            stack.assign(1, whole);
            while (!stack.empty())
            {
                const ContactWindow w = stack.back();
                stack.pop_back();
                const double e = circle.arcAllowance(w.a, w.b);
                const TimeInterval over = quadraticContact(q, w.ca, w.cb, w.a, w.b, reach + e + w.rb);
                if (over.empty())
                    continue;
                if (e == 0.0 && w.ra == w.rb)
                {
                    appendContact(out, over);
                    continue;
                }
                const TimeInterval under = quadraticContact(q, w.ca, w.cb, w.a, w.b, reach - e + w.ra);
                const bool agree = !under.empty() && std::abs(over.begin - under.begin) <= tol &&
                                   std::abs(over.end - under.end) <= tol;
                if (agree || w.b - w.a <= tol)
                {
                    appendContact(out, over);
                    continue;
                }
                const double mid = 0.5 * (w.a + w.b);
                const Eigen::Vector2d cm = circle.centreAt(mid);
                const double rm = circle.radiusAt(mid);
                stack.push_back({mid, w.b, cm, w.cb, rm, w.rb});
                stack.push_back({w.a, mid, w.ca, cm, w.ra, rm});
            }
        }
    } // namespace

    SafeIntervalCalculator::SafeIntervalCalculator(const CircleFootprint &car, const SafeIntervalOptions &options)
        : car_(car), options_(options)
    {
    }

    void SafeIntervalCalculator::collidePiece(const std::vector<Circle> &probe, const ObstaclePrediction &obstacle,
                                              const MotionSegment &piece, const std::vector<double> &offsets,
                                              double radius, IntervalList &out) const
    {
        const double tol = std::max(1e-6, options_.bisectionTolerance);
        std::vector<ContactWindow> stack;
        for (double d : offsets)
        {
            const OffsetCircleMotion circle(obstacle, piece, d);
            const ContactWindow whole = circle.window(piece.t0, piece.t1);
            const double e0 = circle.arcAllowance(whole.a, whole.b);
            const bool exact = e0 == 0.0 && whole.ra == whole.rb;
            for (const Circle &q : probe)
            {
                // The whole piece first: most probe circles never come near the obstacle, and a
                // straight, certain piece needs nothing more.
                const TimeInterval contact =
                    quadraticContact(q.centre, whole.ca, whole.cb, whole.a, whole.b, q.radius + radius + e0 + whole.rb);
                if (contact.empty())
                    continue;
                if (exact)
                    appendContact(out, contact);
                else
                    bisectContact(circle, whole, q.centre, q.radius + radius, tol, stack, out);
            }
        }
    }

    SafeIntervalCalculator::PreparedObstacle SafeIntervalCalculator::prepare(const ObstaclePrediction &obstacle) const
    {
        PreparedObstacle p;
        p.obstacle = &obstacle;
        obstacle.coveringCircles(p.offsets, p.radius);
        double maxOffset = 0.0;
        for (double d : p.offsets)
            maxOffset = std::max(maxOffset, std::abs(d));
        for (const MotionSegment &seg : obstacle.segments(options_.horizonStart, options_.horizonEnd))
        {
            // Split pieces that turn a lot so the arc-vs-chord bound stays small.
            const double turn = std::abs(angleDifference(seg.pose1.theta, seg.pose0.theta));
            const int parts = std::max(1, static_cast<int>(std::ceil(turn / options_.maxHeadingStep)));
            for (int k = 0; k < parts; ++k)
            {
                const double a = seg.t0 + (seg.t1 - seg.t0) * k / parts;
                const double b = seg.t0 + (seg.t1 - seg.t0) * (k + 1) / parts;
                p.pieces.push_back({a, b, interpolatePiece(seg, a), interpolatePiece(seg, b)});
                // Every covering circle lies within maxOffset + radius (+ uncertainty) of the pose
                // centre, which moves linearly on the piece: the reach of a cheap rejection test.
                p.reach.push_back(maxOffset + p.radius + obstacle.uncertaintyRadius(b));
            }
        }
        return p;
    }

    void SafeIntervalCalculator::collide(const std::vector<Circle> &probe, const Circle &probeBound,
                                         const PreparedObstacle &prepared, IntervalList &hits) const
    {
        for (std::size_t k = 0; k < prepared.pieces.size(); ++k)
        {
            const MotionSegment &piece = prepared.pieces[k];
            const Eigen::Vector2d p0(piece.pose0.x, piece.pose0.y), p1(piece.pose1.x, piece.pose1.y);
            if (quadraticContact(probeBound.centre, p0, p1, piece.t0, piece.t1, probeBound.radius + prepared.reach[k])
                    .empty())
                continue;
            collidePiece(probe, *prepared.obstacle, piece, prepared.offsets, prepared.radius, hits);
        }
    }

    Circle SafeIntervalCalculator::boundingCircle(const std::vector<Circle> &probe)
    {
        Circle b;
        if (probe.empty())
            return b;
        for (const Circle &c : probe)
            b.centre += c.centre;
        b.centre /= static_cast<double>(probe.size());
        for (const Circle &c : probe)
            b.radius = std::max(b.radius, (c.centre - b.centre).norm() + c.radius);
        // A hair more so that rounding in the rejection test never drops a touching circle.
        b.radius += 1e-9 * (1.0 + b.radius);
        return b;
    }

    IntervalList SafeIntervalCalculator::collisionIntervals(const std::vector<Circle> &probe,
                                                            const ObstaclePrediction &obstacle) const
    {
        IntervalList hits;
        collide(probe, boundingCircle(probe), prepare(obstacle), hits);
        return mergeIntervals(std::move(hits));
    }

    IntervalList SafeIntervalCalculator::safeIntervals(const std::vector<Circle> &probe,
                                                       const ObstacleList &obstacles) const
    {
        std::vector<PreparedObstacle> prepared;
        prepared.reserve(obstacles.size());
        for (const auto &o : obstacles)
            prepared.push_back(prepare(*o));
        IntervalList hits;
        return safeIntervals(probe, prepared, hits);
    }

    IntervalList SafeIntervalCalculator::safeIntervals(const std::vector<Circle> &probe,
                                                       const std::vector<PreparedObstacle> &prepared,
                                                       IntervalList &hits) const
    {
        hits.clear();
        const Circle bound = boundingCircle(probe);
        for (const PreparedObstacle &p : prepared)
            collide(probe, bound, p, hits);
        hits = mergeIntervals(std::move(hits)); // merged in its own buffer, which hits keeps for the next call
        return complementWithin(hits, options_.horizonStart, options_.horizonEnd);
    }

    std::vector<Circle> SafeIntervalCalculator::segmentCover(const PathGeometry &geometry, double sa, double sb,
                                                             double positionRate, double headingRate) const
    {
        std::vector<Circle> cover;
        segmentCover(geometry, sa, sb, positionRate, headingRate, cover);
        return cover;
    }

    template <typename Geometry>
    void SafeIntervalCalculator::segmentCover(const Geometry &geometry, double sa, double sb, double positionRate,
                                              double headingRate, std::vector<Circle> &cover) const
    {
        const double length = sb - sa;
        const double growth = positionRate + car_.maxAbsOffset() * headingRate; // |d centre / ds| bound
        const int pieces =
            std::max(1, static_cast<int>(std::ceil(length * growth / (2.0 * std::max(1e-3, options_.sweepInflation)))));
        cover.clear();
        cover.reserve(static_cast<std::size_t>(pieces) * car_.offsets().size());
        const double half = 0.5 * length / pieces;
        for (int k = 0; k < pieces; ++k)
        {
            const double sm = sa + (k + 0.5) * length / pieces;
            const Pose2 pose = geometry(sm).pose;
            // CircleFootprint::circleAt()'s centres, with the heading's cosine and sine once per pose.
            const double cosTheta = std::cos(pose.theta), sinTheta = std::sin(pose.theta);
            for (const double offset : car_.offsets())
            {
                Circle circle{Eigen::Vector2d(pose.x + offset * cosTheta, pose.y + offset * sinTheta), car_.radius()};
                // Every centre of this piece is within half * (rate of that centre) of the midpoint centre.
                circle.radius += half * (positionRate + std::abs(offset) * headingRate);
                cover.push_back(circle);
            }
        }
    }

    std::vector<IntervalList> SafeIntervalCalculator::nodeSafeIntervals(const GeometricPath &path,
                                                                        const ObstacleList &obstacles) const
    {
        std::vector<IntervalList> out;
        out.reserve(path.size());
        std::vector<PreparedObstacle> prepared;
        for (const auto &o : obstacles)
            prepared.push_back(prepare(*o));
        IntervalList hits;
        for (const PathNode &n : path)
            out.push_back(safeIntervals(car_.circlesAt(n.pose), prepared, hits));
        return out;
    }

    std::vector<IntervalList> SafeIntervalCalculator::segmentSafeIntervals(const GeometricPath &path,
                                                                           const PathGeometry &geometry,
                                                                           const ObstacleList &obstacles) const
    {
        std::vector<IntervalList> out;
        if (path.size() < 2)
            return out;
        // The default geometry is called directly (no copy of the path, no std::function per pose).
        std::size_t segment = 0; // the one being covered
        const auto linear = [&](double s) { return detail::linearPathNode(path, s, segment); };
        out.reserve(path.size() - 1);
        std::vector<PreparedObstacle> prepared;
        prepared.reserve(obstacles.size());
        for (const auto &o : obstacles)
            prepared.push_back(prepare(*o));
        IntervalList hits;
        std::vector<Circle> cover; // reused by every segment
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            segment = i;
            const PathNode &a = path[i], &b = path[i + 1];
            const double ds = b.s - a.s;
            double positionRate = 1.0, headingRate = options_.curvatureBound;
            if (!geometry)
            {
                // Exact rates of the linear interpolation between the two nodes.
                const double chord = std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y);
                positionRate = chord / ds;
                headingRate = std::abs(angleDifference(b.pose.theta, a.pose.theta)) / ds;
            }
            if (geometry)
                segmentCover(geometry, a.s, b.s, positionRate, headingRate, cover);
            else
                segmentCover(linear, a.s, b.s, positionRate, headingRate, cover);
            out.push_back(safeIntervals(cover, prepared, hits));
        }
        return out;
    }
} // namespace lastmile::timing
