#include "lastmile/ompl_ext/spaces/CurveSegment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/ompl_ext/spaces/CurveEndPoseCache.h"

namespace lastmile
{
    PathNode advanceAlongCurve(const PathNode &start, const CubicCurvatureCurve &curve, double s)
    {
        const double clamped = std::min(std::max(s, 0.0), curve.length());
        Pose2 pose = compose(start.pose, curve.poseAt(clamped));
        pose.theta = normalizeAngle(pose.theta);
        PathNode out;
        out.pose = pose;
        out.kappa = curve.kappaAt(clamped);
        out.s = start.s + clamped;
        return out;
    }

    PathNode curveEnd(const PathNode &start, const CubicCurvatureCurve &curve)
    {
        // advanceAlongCurve(start, curve, curve.length()), with the curve's end pose remembered.
        PathNode out;
        out.pose = compose(start.pose, cachedEndPose(curve));
        out.pose.theta = normalizeAngle(out.pose.theta);
        out.kappa = curve.kappaAt(curve.length());
        out.s = start.s + curve.length();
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
