#include "lastmile/timing/TimingProblemBuilder.h"

#include <algorithm>

namespace lastmile::timing
{
    TimingProblemBuilder::TimingProblemBuilder(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                               const MotionLimits &limits, bool shrinkWindows)
        : data_(data), bounds_(bounds), limits_(limits),
          // Speeds are kept this far above 0 (the same margin as below vmax) so rounding never makes
          // a control speed negative.
          speedFloor_(data.limits.maxSpeed - limits.maxSpeed), shrinkWindows_(shrinkWindows)
    {
    }

    double TimingProblemBuilder::windowLower(std::size_t i) const
    {
        const double lo = bounds_.lower[i], hi = bounds_.upper[i];
        return shrinkWindows_ && hi - lo > 4.0 * WINDOW_MARGIN ? lo + WINDOW_MARGIN : lo;
    }

    double TimingProblemBuilder::windowUpper(std::size_t i) const
    {
        const double lo = bounds_.lower[i], hi = bounds_.upper[i];
        return shrinkWindows_ && hi - lo > 4.0 * WINDOW_MARGIN ? hi - WINDOW_MARGIN : hi;
    }

    SegmentResidualSpec TimingProblemBuilder::spec(std::size_t i) const
    {
        SegmentResidualSpec s;
        s.ds = data_.segmentLengths[i];
        s.accelWeight = data_.accelerationWeight();
        s.speedFloor = speedFloor_;
        s.maxSpeed = limits_.maxSpeed;
        s.maxAccel = limits_.maxAccel;
        s.windowLower = windowLower(i + 1);
        s.windowUpper = windowUpper(i + 1);
        s.last = i + 2 == data_.nodeCount();
        s.startTime = data_.startTime;
        s.timeWeight = data_.timeWeight();
        return s;
    }

    void TimingProblemBuilder::build(ceres::Problem &problem, std::vector<double> &x, AugmentedLagrangianState &al,
                                     double speedBoundAbove) const
    {
        const std::size_t n = data_.nodeCount();
        al.lambda.assign(constraintCount(), 0.0);
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            const SegmentResidualSpec s = spec(i);
            // The last node's block is t_{n-1} alone: v_{n-1} = 0 stays in x but is no variable.
            problem.AddParameterBlock(&x[2 * i + 2], s.last ? 1 : 2);
            if (!s.last && x[2 * i + 3] > speedBoundAbove)
                problem.SetParameterLowerBound(&x[2 * i + 2], 1, speedFloor_);
            problem.AddResidualBlock(new SegmentResidual(s, &al, i * CONSTRAINTS_PER_SEGMENT), nullptr, &x[2 * i],
                                     &x[2 * i + 2]);
        }
        problem.SetParameterBlockConstant(&x[0]);
    }

    void TimingProblemBuilder::evaluateConstraints(const std::vector<double> &x, std::vector<double> &g,
                                                   std::vector<double> &scale) const
    {
        const std::size_t n = data_.nodeCount();
        g.assign(constraintCount(), -1.0);
        scale.assign(constraintCount(), 1.0);
        for (std::size_t i = 0; i + 1 < n; ++i)
            segmentConstraints(spec(i), x[2 * i], x[2 * i + 1], x[2 * i + 2], x[2 * i + 3],
                               &g[i * CONSTRAINTS_PER_SEGMENT], nullptr, &scale[i * CONSTRAINTS_PER_SEGMENT]);
    }
} // namespace lastmile::timing
