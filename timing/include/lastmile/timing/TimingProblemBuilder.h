#pragma once

#include <vector>

#include <ceres/problem.h>

#include "lastmile/timing/TimingCosts.h"
#include "lastmile/timing/TimingProblemData.h"

namespace lastmile::timing
{
    /** \brief Inequality constraints (augmented-Lagrangian multipliers) per segment: speed and acceleration. */
    constexpr std::size_t CONSTRAINTS_PER_SEGMENT = 6;
    /** \brief Inequality constraints per node: time window and speed range. */
    constexpr std::size_t CONSTRAINTS_PER_NODE = 4;

    /**
     * \brief Builds the Ceres problem of one interval sequence: variables t_1..t_{n-1} and
     * v_1..v_{n-2} (t_0, v_0 and v_{n-1} = 0 held constant), the objective residuals
     * (TraversalTimeCost, AccelerationCost) and every inequality constraint as an
     * augmented-Lagrangian penalty: SafeIntervalBounds (t_i in its window), NodeSpeedBounds,
     * SpeedLimitPenalty, AccelerationLimitPenalty. Ceres' parameter bounds are not used: they are
     * enforced by projecting the trust-region step, which stalled with many active speed bounds.
     * The windows are shrunk by a small margin so that the tiny AL violations stay inside the true ones.
     */
    class TimingProblemBuilder
    {
    public:
        /** \e limits are what the problem enforces (normally the true limits shrunk by a small margin). */
        TimingProblemBuilder(const TimingProblemData &data, const NodeTimeBounds &bounds, const MotionLimits &limits);

        /**
         * \brief Add every residual block and bound to \e problem over the storage \e t and \e v (size n,
         * which must outlive the problem); sizes \e al's multipliers.
         */
        void build(ceres::Problem &problem, std::vector<double> &t, std::vector<double> &v,
                   AugmentedLagrangianState &al) const;

        /** \brief Values g (<= 0 when satisfied) of all inequality constraints at (t, v), in multiplier order. */
        void evaluateConstraints(const std::vector<double> &t, const std::vector<double> &v,
                                 std::vector<double> &g) const;

        /** \brief Window margin, s: the windows the problem enforces are the chosen ones shrunk by this. */
        static constexpr double WINDOW_MARGIN = 1e-6;

    private:
        double windowLower(std::size_t i) const;
        double windowUpper(std::size_t i) const;

        const TimingProblemData &data_;
        NodeTimeBounds bounds_;
        MotionLimits limits_;
        double speedFloor_;
    };
} // namespace lastmile::timing
