#include "lastmile/ompl_ext/spaces/CurveSegment.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "lastmile/ompl_ext/spaces/CurveEndPoseCache.h"

namespace lastmile
{
    PathNode advanceAlongCurve(const PathNode &start, const CubicCurvatureCurve &curve, double s)
    {
        const double clamped = std::min(std::max(s, 0.0), curve.length());
        Pose2 local = curve.poseAt(clamped);
        if (start.reverse)
            local = backwardsPose(local);
        Pose2 pose = compose(start.pose, local);
        pose.theta = normalizeAngle(pose.theta);
        PathNode out;
        out.pose = pose;
        out.kappa = curve.kappaAt(clamped);
        out.s = start.s + clamped;
        out.reverse = start.reverse;
        return out;
    }

    Pose2 backwardsPose(const Pose2 &forward)
    {
        return Pose2{-forward.x, forward.y, -forward.theta};
    }

    CubicCurvatureCurve backwardsCurve(const CubicCurvatureCurve &curve)
    {
        return curve.reversed().mirrored();
    }

    PathNode curveEnd(const PathNode &start, const CubicCurvatureCurve &curve)
    {
        // advanceAlongCurve(start, curve, curve.length()), with the curve's end pose remembered.
        const Pose2 local = cachedEndPose(curve);
        PathNode out;
        out.pose = compose(start.pose, start.reverse ? backwardsPose(local) : local);
        out.pose.theta = normalizeAngle(out.pose.theta);
        out.kappa = curve.kappaAt(curve.length());
        out.s = start.s + curve.length();
        out.reverse = start.reverse;
        return out;
    }

    PathNode flipped(const PathNode &node)
    {
        PathNode out = node;
        out.pose.theta = normalizeAngle(node.pose.theta + M_PI);
        out.kappa = -node.kappa;
        return out;
    }

    GeometricPath sampleSegments(const std::vector<CurveSegment> &segments, double spacing)
    {
        if (!std::isfinite(spacing) || !(spacing > 0.0))
            throw std::invalid_argument("sampleSegments: spacing must be a positive finite number");
        GeometricPath out;
        double s0 = segments.empty() ? 0.0 : segments.front().start.s;
        for (const CurveSegment &seg : segments)
        {
            PathNode start = seg.start;
            start.s = s0;
            const std::vector<PathNode> local = seg.curve.sample(spacing);
            if (!out.empty())
                out.back().reverse = seg.start.reverse; // the junction node starts this segment's stretch
            for (std::size_t i = out.empty() ? 0 : 1; i < local.size(); ++i)
                out.push_back(advanceAlongCurve(start, seg.curve, local[i].s));
            s0 += seg.curve.length();
        }
        return out;
    }

    std::vector<CurveSegment> splitCurve(const PathNode &start, const CubicCurvatureCurve &curve, double maxPieceLength)
    {
        if (!std::isfinite(maxPieceLength) || !(maxPieceLength > 0.0))
            throw std::invalid_argument("splitCurve: maxPieceLength must be a positive finite number");
        const double length = curve.length();
        const int pieces = static_cast<int>(std::floor(length / maxPieceLength)) + 1;
        if (pieces == 1)
            return {CurveSegment{start, curve}};
        const double step = length / pieces;
        std::vector<CurveSegment> out;
        out.reserve(static_cast<std::size_t>(pieces));
        PathNode from = start;
        for (int k = 1; k <= pieces; ++k)
        {
            // The last piece ends at the curve's own length, not at pieces * step (rounding).
            CurveSegment piece{from, curve.subCurve((k - 1) * step, k < pieces ? k * step : length)};
            from = piece.end();
            out.push_back(std::move(piece));
        }
        return out;
    }

    std::vector<CurveSegment> drivenOpposite(const std::vector<CurveSegment> &segments)
    {
        std::vector<CurveSegment> out;
        out.reserve(segments.size());
        double s = segments.empty() ? 0.0 : segments.front().start.s;
        for (auto it = segments.rbegin(); it != segments.rend(); ++it)
        {
            CurveSegment seg{it->end(), backwardsCurve(it->curve)};
            seg.start.reverse = !it->start.reverse;
            seg.start.s = s;
            s += seg.curve.length();
            out.push_back(seg);
        }
        return out;
    }

    bool hasCusp(const std::vector<CurveSegment> &segments)
    {
        for (std::size_t i = 1; i < segments.size(); ++i)
            if (segments[i].start.reverse != segments[i - 1].start.reverse)
                return true;
        return false;
    }

    std::vector<std::vector<CurveSegment>> splitAtCusps(const std::vector<CurveSegment> &segments)
    {
        std::vector<std::vector<CurveSegment>> stretches;
        for (std::size_t i = 0; i < segments.size(); ++i)
        {
            if (i == 0 || segments[i].start.reverse != segments[i - 1].start.reverse)
                stretches.emplace_back();
            stretches.back().push_back(segments[i]);
        }
        return stretches;
    }

    std::vector<CurveSegment> joinStretches(const std::vector<std::vector<CurveSegment>> &stretches)
    {
        std::vector<CurveSegment> out;
        double s = 0.0;
        for (const std::vector<CurveSegment> &stretch : stretches)
            for (const CurveSegment &seg : stretch)
            {
                if (out.empty())
                    s = seg.start.s;
                out.push_back(seg);
                out.back().start.s = s;
                s += seg.curve.length();
            }
        return out;
    }

    std::vector<CurveSegment>
    processPerStretch(const std::vector<CurveSegment> &segments,
                      const std::function<std::vector<CurveSegment>(const std::vector<CurveSegment> &)> &process)
    {
        if (!hasCusp(segments) && (segments.empty() || !segments.front().start.reverse))
            return process(segments);
        std::vector<std::vector<CurveSegment>> stretches = splitAtCusps(segments);
        for (std::vector<CurveSegment> &stretch : stretches)
        {
            const bool backwards = stretch.front().start.reverse;
            const PathNode first = stretch.front().start;
            std::vector<CurveSegment> done = process(backwards ? drivenOpposite(stretch) : stretch);
            if (done.empty())
                return {};
            stretch = backwards ? drivenOpposite(done) : std::move(done);
            // A reversed stretch's first state was the process's last one, kept only to its tolerance: exactly.
            stretch.front().start.pose = first.pose;
            stretch.front().start.kappa = first.kappa;
        }
        return joinStretches(stretches);
    }

    double totalLength(const std::vector<CurveSegment> &segments)
    {
        double sum = 0.0;
        for (const CurveSegment &seg : segments)
            sum += seg.curve.length();
        return sum;
    }
    PathNode pathStateAt(const std::vector<CurveSegment> &segments, double s)
    {
        if (segments.empty())
            throw std::invalid_argument("pathStateAt: no segments");
        // The last segment whose start is at or before s.
        const auto next = std::upper_bound(segments.begin(), segments.end(), s,
                                           [](double x, const CurveSegment &seg) { return x < seg.start.s; });
        const CurveSegment &seg = next == segments.begin() ? segments.front() : *(next - 1);
        return seg.at(s - seg.start.s);
    }

    GeometricPath segmentNodes(const std::vector<CurveSegment> &segments)
    {
        GeometricPath nodes;
        for (const CurveSegment &seg : segments)
            nodes.push_back(seg.start);
        if (!segments.empty())
            nodes.push_back(segments.back().end());
        return nodes;
    }

    bool curveWithinLimits(const CubicCurvatureCurve &curve, const VehicleParams &vehicle)
    {
        return curve.maxAbsCurvature() <= vehicle.maxCurvature * (1.0 + CURVE_LIMIT_TOLERANCE) &&
               curve.maxAbsCurvatureRate() <= vehicle.maxCurvatureRate * (1.0 + CURVE_LIMIT_TOLERANCE);
    }
} // namespace lastmile
