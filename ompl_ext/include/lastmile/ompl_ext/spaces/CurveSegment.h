#pragma once

#include <functional>
#include <vector>

#include "lastmile/core/PathNode.h"
#include "lastmile/core/VehicleParams.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    /**
     * \brief A state (x, y, theta, kappa) moved \e s along \e curve, whose start frame is \e start's pose.
     *
     * The one motion model shared by the planner's extend step, the state space's interpolate() and the
     * control-based CurveStatePropagator. The curve's own kappa0 is used (callers pass curves that start
     * at start.kappa); theta is wrapped to (-pi, pi]; the result's s is start.s + s.
     *
     * With start.reverse the curve is driven backwards: \e curve is the steering curvature over the distance
     * driven, the position moves against the heading and dtheta/ds = -kappa, so the pose in the start frame is
     * backwardsPose() of the curve's own pose. The result keeps start.reverse.
     */
    PathNode advanceAlongCurve(const PathNode &start, const CubicCurvatureCurve &curve, double s);

    /**
     * \brief The pose reached driving backwards with the steering curvature of a curve whose forward pose (in its
     * start frame) is \e forward: (-x, y, -theta), the mirror image about the start's lateral axis.
     */
    Pose2 backwardsPose(const Pose2 &forward);

    /**
     * \brief The steering curvature of \e curve read from its end: kappa_b(s) = kappa(s_f - s). Driving
     * backwards from B to A traces exactly the poses of driving forward from A to B, with the same steering
     * curvature: a forward curve A -> B driven backwards from B is backwardsCurve() of it (and back again).
     */
    CubicCurvatureCurve backwardsCurve(const CubicCurvatureCurve &curve);

    /** \brief advanceAlongCurve() to the end of the curve. */
    PathNode curveEnd(const PathNode &start, const CubicCurvatureCurve &curve);

    /** \brief The state \e node flipped for the goal tree: theta + pi, -kappa (same place, driven the other way). */
    PathNode flipped(const PathNode &node);

    /**
     * \brief One edge of a lastmile path, in the driving direction: a cubic-curvature curve starting at
     * \e start (pose and curvature; start.s is the arc length of the path before this edge), driven backwards
     * when start.reverse (see advanceAlongCurve()): \e curve is always the steering curvature along the
     * distance driven, so curve.kappa0 is start.kappa in either direction.
     */
    struct CurveSegment
    {
        PathNode start;
        CubicCurvatureCurve curve;

        /** \brief The state \e s along this segment (s clamped to [0, length]). */
        PathNode at(double s) const { return advanceAlongCurve(start, curve, s); }
        PathNode end() const { return curveEnd(start, curve); }
    };

    /**
     * \brief Dense samples of consecutive segments: every segment sampled at most \e spacing apart
     * (ends included, the shared junction node once), s accumulated from the first segment's start.s.
     * \throws std::invalid_argument when spacing is not a positive finite number
     */
    GeometricPath sampleSegments(const std::vector<CurveSegment> &segments, double spacing);

    /**
     * \brief The state at path arc length \e s of consecutive \e segments (s measured like their start.s;
     * clamped to the path). Binary search over the segments: O(log n).
     * \throws std::invalid_argument for an empty segment list
     */
    PathNode pathStateAt(const std::vector<CurveSegment> &segments, double s);

    /** \brief The junction nodes of consecutive segments: every segment's start, then the last end. */
    GeometricPath segmentNodes(const std::vector<CurveSegment> &segments);

    /** \brief Relative slack of curveWithinLimits() (see there). */
    constexpr double CURVE_LIMIT_TOLERANCE = 1e-6;

    /**
     * \brief True when \e curve keeps |kappa| <= max_curvature and |dkappa/ds| <= max_curvature_rate over its
     * whole length, each with CURVE_LIMIT_TOLERANCE relative slack (false for a NaN maximum). The slack
     * is for curves that touch a limit exactly (the library's extreme levels): 1e-6, not 1e-9, because a
     * curve re-solved between two states on a short piece (a path interpolated every few centimetres)
     * moves its curvature by up to ~1e-8 / length^2 through the solver's 1e-8 m end tolerance.
     */
    bool curveWithinLimits(const CubicCurvatureCurve &curve, const VehicleParams &vehicle);

    /**
     * \brief The edges of lastmile's paths are shorter than this fraction of the car length (curves are
     * cut by splitCurve()): the timing layer relies on short edges.
     */
    constexpr double MAX_EDGE_CAR_FRACTION = 0.75;

    /**
     * \brief \e curve driven from \e start, cut into the fewest equal pieces shorter than \e maxPieceLength
     * (CubicCurvatureCurve::subCurve, exact): each piece starts where the previous one ends, s counted on
     * from start.s. One piece, \e curve itself, when it is already shorter.
     * \throws std::invalid_argument when maxPieceLength is not a positive finite number
     */
    std::vector<CurveSegment> splitCurve(const PathNode &start, const CubicCurvatureCurve &curve,
                                         double maxPieceLength);

    /**
     * \brief The same poses driven the other way: the segments from the last end back to the first start,
     * each with the opposite direction and backwardsCurve() of its curve; s counted from the first start.s.
     * Applied twice it gives the segments back (up to rounding).
     */
    std::vector<CurveSegment> drivenOpposite(const std::vector<CurveSegment> &segments);

    /** \brief True when the direction changes between two consecutive segments. */
    bool hasCusp(const std::vector<CurveSegment> &segments);

    /** \brief The segments cut at their cusps into stretches of one direction each (in order). */
    std::vector<std::vector<CurveSegment>> splitAtCusps(const std::vector<CurveSegment> &segments);

    /** \brief The stretches one after the other, s counted on from the first segment's start.s. */
    std::vector<CurveSegment> joinStretches(const std::vector<std::vector<CurveSegment>> &stretches);

    /**
     * \brief \e process (a path improvement for forward paths, which keeps its ends) applied to every stretch
     * of one direction on its own, so nothing crosses a cusp: a forward stretch as it is, a reversed one as
     * its drivenOpposite() (a forward path through the same poses), turned back afterwards, its first state
     * kept exactly (it was the process's last, which the process keeps to its tolerance); the stretches
     * rejoined. A forward path without cusps goes to \e process unchanged. Empty when \e process returns
     * empty for a stretch.
     */
    std::vector<CurveSegment>
    processPerStretch(const std::vector<CurveSegment> &segments,
                      const std::function<std::vector<CurveSegment>(const std::vector<CurveSegment> &)> &process);

    /** \brief Sum of the segments' arc lengths, m. */
    double totalLength(const std::vector<CurveSegment> &segments);
} // namespace lastmile
