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
        const bool uncertain = obstacle.hasUncertainty();
        const double totalTurn = std::abs(angleDifference(piece.pose1.theta, piece.pose0.theta));
        const double T = piece.t1 - piece.t0;

        struct Window
        {
            double a, b;
        };
        std::vector<Window> stack;
        for (double d : offsets)
        {
            // Exactly the first window of the bisection below, so both paths give identical intervals.
            const Eigen::Vector2d c0 = offsetCentre(interpolatePiece(piece, piece.t0), d),
                                  c1 = offsetCentre(interpolatePiece(piece, piece.t1), d);
            const double h0 = T > 0.0 ? 0.5 * totalTurn * (piece.t1 - piece.t0) / T : 0.0;
            const double e0 = std::abs(d) * ((1.0 - std::cos(h0)) + (h0 - std::sin(h0)));
            const double r0 = uncertain ? obstacle.uncertaintyRadius(piece.t0) : 0.0;
            const double r1 = uncertain ? obstacle.uncertaintyRadius(piece.t1) : 0.0;
            const bool exact = e0 == 0.0 && r0 == r1;
            for (const Circle &q : probe)
            {
                // The whole piece first: most probe circles never come near the obstacle, and a
                // straight, certain piece needs nothing more.
                const TimeInterval whole =
                    quadraticContact(q.centre, c0, c1, piece.t0, piece.t1, q.radius + radius + e0 + r1);
                if (whole.empty())
                    continue;
                if (exact)
                {
                    out.push_back(whole);
                    continue;
                }
                // Depth-first bisection over windows of the piece.
                stack.assign(1, {piece.t0, piece.t1});
                while (!stack.empty())
                {
                    const Window w = stack.back();
                    stack.pop_back();
                    const Pose2 pa = interpolatePiece(piece, w.a), pb = interpolatePiece(piece, w.b);
                    const Eigen::Vector2d ca = offsetCentre(pa, d), cb = offsetCentre(pb, d);
                    // The offset circle follows an arc while the heading turns; it stays within
                    // |d| ((1 - cos(h)) + (h - sin(h))), h = half the turn, of the straight line between
                    // its end positions (radial and tangential parts bounded separately).
                    const double h = T > 0.0 ? 0.5 * totalTurn * (w.b - w.a) / T : 0.0;
                    const double e = std::abs(d) * ((1.0 - std::cos(h)) + (h - std::sin(h)));
                    const double rb = uncertain ? obstacle.uncertaintyRadius(w.b) : 0.0;
                    const double ra = uncertain ? obstacle.uncertaintyRadius(w.a) : 0.0;
                    const TimeInterval over = quadraticContact(q.centre, ca, cb, w.a, w.b, q.radius + radius + e + rb);
                    if (over.empty())
                        continue;
                    if (e == 0.0 && ra == rb)
                    {
                        out.push_back(over);
                        continue;
                    }
                    const TimeInterval under = quadraticContact(q.centre, ca, cb, w.a, w.b, q.radius + radius - e + ra);
                    const bool agree = !under.empty() && std::abs(over.begin - under.begin) <= tol &&
                                       std::abs(over.end - under.end) <= tol;
                    if (agree || w.b - w.a <= tol)
                    {
                        out.push_back(over);
                        continue;
                    }
                    const double mid = 0.5 * (w.a + w.b);
                    stack.push_back({mid, w.b});
                    stack.push_back({w.a, mid});
                }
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
