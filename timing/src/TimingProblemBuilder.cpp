#include "lastmile/timing/TimingProblemBuilder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/manifold.h>

namespace lastmile::timing
{
    TimingProblemBuilder::TimingProblemBuilder(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                               const MotionLimits &limits, bool shrinkWindows, bool variableDeparture)
        : data_(data), bounds_(bounds), limits_(limits),
          // Speeds are kept this far above 0 (the same margin as below vmax) so rounding never makes
          // a control speed negative.
          speedFloor_(data.limits.maxSpeed - limits.maxSpeed), accelWeight_(data.accelerationWeight()),
          timeWeight_(data.timeWeight()),
          // Every segment's own limit (its direction's or lower) is shrunk by the same factor as the forward one.
          speedScale_(limits.maxSpeed / data.limits.maxSpeed), shrinkWindows_(shrinkWindows),
          variableDeparture_(variableDeparture)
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

    double TimingProblemBuilder::segmentMaxSpeed(std::size_t i) const
    {
        // The forward limit as the caller shrank it (bitwise), any other one by the same factor.
        const double own = data_.maxSpeed(i);
        return own == data_.limits.maxSpeed ? limits_.maxSpeed : own * speedScale_;
    }

    SegmentResidualSpec TimingProblemBuilder::spec(std::size_t i) const
    {
        SegmentResidualSpec s;
        s.ds = data_.segmentLengths[i];
        s.accelWeight = accelWeight_;
        s.speedFloor = speedFloor_;
        s.maxSpeed = segmentMaxSpeed(i);
        s.last = i + 2 == data_.nodeCount();
        s.endMaxSpeed = s.last ? s.maxSpeed : std::min(s.maxSpeed, segmentMaxSpeed(i + 1));
        s.maxAccel = limits_.maxAccel;
        s.windowLower = windowLower(i + 1);
        s.windowUpper = windowUpper(i + 1);
        s.startTime = data_.startTime;
        s.timeWeight = timeWeight_;
        s.dwell = data_.dwell(i);
        s.startAtRest = data_.isCusp(i);
        s.endAtRest = data_.isCusp(i + 1);
        return s;
    }

    void TimingProblemBuilder::build(ceres::Problem &problem, std::vector<double> &x, AugmentedLagrangianState &al,
                                     double speedBoundAbove) const
    {
        const std::size_t n = data_.nodeCount();
        const std::vector<double> lower = lowerBounds(x, speedBoundAbove);
        std::vector<std::unique_ptr<SegmentResidual>> blocks = residuals(al);
        // A waiting car's departure t_0 is free; its speed v_0 = 0 is held by the manifold.
        if (variableDeparture_)
            problem.AddParameterBlock(&x[0], 2, new ceres::SubsetManifold(2, {1}));
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            // The last node's block is t_{n-1} alone: v_{n-1} = 0 stays in x but is no variable.
            const bool last = i + 2 == n;
            if (data_.isCusp(i + 1)) // at rest: v = 0 is held by the manifold
                problem.AddParameterBlock(&x[2 * i + 2], 2, new ceres::SubsetManifold(2, {1}));
            else
                problem.AddParameterBlock(&x[2 * i + 2], last ? 1 : 2);
            if (!last && std::isfinite(lower[2 * i + 3]))
                problem.SetParameterLowerBound(&x[2 * i + 2], 1, lower[2 * i + 3]);
            problem.AddResidualBlock(blocks[i].release(), nullptr, &x[2 * i], &x[2 * i + 2]);
        }
        if (variableDeparture_)
            problem.AddResidualBlock(departureResidual(al).release(), nullptr, &x[0]);
        else
            problem.SetParameterBlockConstant(&x[0]);
    }

    std::unique_ptr<DepartureWindowResidual>
    TimingProblemBuilder::departureResidual(const AugmentedLagrangianState &al) const
    {
        if (!variableDeparture_)
            return nullptr;
        return std::make_unique<DepartureWindowResidual>(windowLower(0), windowUpper(0), &al,
                                                         (data_.nodeCount() - 1) * CONSTRAINTS_PER_SEGMENT);
    }

    std::vector<std::unique_ptr<SegmentResidual>> TimingProblemBuilder::residuals(AugmentedLagrangianState &al) const
    {
        const std::size_t n = data_.nodeCount();
        al.lambda.assign(constraintCount(), 0.0);
        std::vector<std::unique_ptr<SegmentResidual>> blocks;
        blocks.reserve(n - 1);
        for (std::size_t i = 0; i + 1 < n; ++i)
            blocks.push_back(std::make_unique<SegmentResidual>(spec(i), &al, i * CONSTRAINTS_PER_SEGMENT));
        return blocks;
    }

    std::vector<double> TimingProblemBuilder::lowerBounds(const std::vector<double> &x, double speedBoundAbove) const
    {
        const std::size_t n = data_.nodeCount();
        std::vector<double> lower(2 * n, -std::numeric_limits<double>::infinity());
        for (std::size_t i = 1; i + 1 < n; ++i)
            if (x[2 * i + 1] > speedBoundAbove && !data_.isCusp(i))
                lower[2 * i + 1] = speedFloor_;
        return lower;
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
        if (variableDeparture_) // after the segments' (scale 1 s, as above)
        {
            const std::size_t k = (n - 1) * CONSTRAINTS_PER_SEGMENT;
            g[k] = windowLower(0) - x[0];
            g[k + 1] = x[0] - windowUpper(0);
        }
    }
} // namespace lastmile::timing
