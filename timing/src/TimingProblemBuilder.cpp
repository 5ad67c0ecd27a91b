#include "lastmile/timing/TimingProblemBuilder.h"

#include <algorithm>

namespace lastmile::timing
{
    TimingProblemBuilder::TimingProblemBuilder(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                               const MotionLimits &limits)
        : data_(data), bounds_(bounds), limits_(limits),
          // Speeds are kept this far above 0 (the same margin as below vmax) so rounding never makes
          // a control speed negative.
          speedFloor_(data.limits.maxSpeed - limits.maxSpeed)
    {
    }

    double TimingProblemBuilder::windowLower(std::size_t i) const
    {
        const double lo = bounds_.lower[i], hi = bounds_.upper[i];
        return hi - lo > 4.0 * WINDOW_MARGIN ? lo + WINDOW_MARGIN : lo;
    }

    double TimingProblemBuilder::windowUpper(std::size_t i) const
    {
        const double lo = bounds_.lower[i], hi = bounds_.upper[i];
        return hi - lo > 4.0 * WINDOW_MARGIN ? hi - WINDOW_MARGIN : hi;
    }

    void TimingProblemBuilder::build(ceres::Problem &problem, std::vector<double> &t, std::vector<double> &v,
                                     AugmentedLagrangianState &al) const
    {
        const std::size_t n = data_.nodeCount();
        const std::size_t nodeBase = (n - 1) * CONSTRAINTS_PER_SEGMENT;
        al.lambda.assign(nodeBase + n * CONSTRAINTS_PER_NODE, 0.0);
        const double wa = data_.accelerationWeight();
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            const double ds = data_.segmentLengths[i];
            double *b[4] = {&t[i], &t[i + 1], &v[i], &v[i + 1]};
            problem.AddResidualBlock(AccelerationCost::create(ds, wa), nullptr, b[0], b[1], b[2], b[3]);
            problem.AddResidualBlock(
                SpeedLimitPenalty::create(ds, speedFloor_, limits_.maxSpeed, &al, i * CONSTRAINTS_PER_SEGMENT), nullptr,
                b[0], b[1], b[2], b[3]);
            problem.AddResidualBlock(
                AccelerationLimitPenalty::create(ds, limits_.maxAccel, &al, i * CONSTRAINTS_PER_SEGMENT + 2), nullptr,
                b[0], b[1], b[2], b[3]);
        }
        for (std::size_t i = 1; i < n; ++i)
            problem.AddResidualBlock(
                SafeIntervalBounds::create(windowLower(i), windowUpper(i), &al, nodeBase + i * CONSTRAINTS_PER_NODE),
                nullptr, &t[i]);
        for (std::size_t i = 1; i + 1 < n; ++i)
            problem.AddResidualBlock(
                NodeSpeedBounds::create(speedFloor_, limits_.maxSpeed, &al, nodeBase + i * CONSTRAINTS_PER_NODE + 2),
                nullptr, &v[i]);
        problem.AddResidualBlock(TraversalTimeCost::create(data_.startTime, data_.timeWeight()), nullptr, &t[n - 1]);
        problem.SetParameterBlockConstant(&t[0]);
        problem.SetParameterBlockConstant(&v[0]);
        problem.SetParameterBlockConstant(&v[n - 1]);
    }

    void TimingProblemBuilder::evaluateConstraints(const std::vector<double> &t, const std::vector<double> &v,
                                                   std::vector<double> &g) const
    {
        const std::size_t n = data_.nodeCount();
        const std::size_t nodeBase = (n - 1) * CONSTRAINTS_PER_SEGMENT;
        g.assign(nodeBase + n * CONSTRAINTS_PER_NODE, -1.0);
        const double vmax = limits_.maxSpeed, amax = limits_.maxAccel;
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            double c, as, ae;
            segmentKinematics(data_.segmentLengths[i], t[i], t[i + 1], v[i], v[i + 1], c, as, ae);
            double *gi = &g[i * CONSTRAINTS_PER_SEGMENT];
            gi[0] = (speedFloor_ - c) / vmax;
            gi[1] = (c - vmax) / vmax;
            gi[2] = as / amax - 1.0;
            gi[3] = -as / amax - 1.0;
            gi[4] = ae / amax - 1.0;
            gi[5] = -ae / amax - 1.0;
        }
        for (std::size_t i = 1; i < n; ++i)
        {
            double *gi = &g[nodeBase + i * CONSTRAINTS_PER_NODE];
            gi[0] = windowLower(i) - t[i];
            gi[1] = t[i] - windowUpper(i);
            if (i + 1 < n)
            {
                gi[2] = (speedFloor_ - v[i]) / vmax;
                gi[3] = (v[i] - vmax) / vmax;
            }
        }
    }
} // namespace lastmile::timing
