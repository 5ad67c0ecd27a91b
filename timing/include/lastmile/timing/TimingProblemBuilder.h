#pragma once

#include <limits>
#include <memory>
#include <vector>

#include <ceres/problem.h>

#include "lastmile/timing/TimingCosts.h"
#include "lastmile/timing/TimingProblemData.h"

namespace lastmile::timing
{
    /**
     * \brief Builds the Ceres problem of one interval sequence: parameter blocks (t_i, v_i) per node
     * (node 0 constant unless the car waits at the start; the last node's block is t_{n-1} alone
     * since v_{n-1} = 0; a cusp's v = 0 is held constant), and one SegmentResidual per segment carrying its objective
     * terms and every inequality constraint as an augmented-Lagrangian penalty (plus the departure window's residual
     * when the car waits at the start). Ceres' parameter bounds are not used: they are enforced by
     * projecting the trust-region step, which stalled with many active speed bounds. The windows
     * are shrunk by a small margin so that the tiny AL violations stay inside the true ones.
     */
    class TimingProblemBuilder
    {
    public:
        /**
         * \e limits are what the problem enforces: the true limits shrunk by a small margin, since the
         * augmented Lagrangian's iterates may violate slightly; \e shrinkWindows likewise shrinks the
         * windows by WINDOW_MARGIN. With \e variableDeparture (a car at rest that the search lets wait at
         * the start) t_0 is a variable too, in node 0's window of \e bounds (the departure window), and
         * v_0 stays 0; without, node 0 is constant and the problem is exactly the one without a wait.
         */
        TimingProblemBuilder(const TimingProblemData &data, const NodeTimeBounds &bounds, const MotionLimits &limits,
                             bool shrinkWindows = true, bool variableDeparture = false);

        /**
         * \brief Add every residual block to \e problem over \e x = (t_0, v_0, t_1, v_1, ...) (size 2n,
         * which must outlive the problem); sizes \e al's multipliers.
         *
         * A node speed that starts above \e speedBoundAbove (m/s) also gets its lower limit as a Ceres
         * bound. Why: from the search's timing the first Gauss-Newton steps drive some speeds far
         * negative (the inactive penalty is invisible to the model); Ceres rejects them and shrinks
         * its trust region by 2, 4, 8, ... then regrows it by at most 3x per step, which cost ~20
         * iterations per subproblem. With a bound Ceres projects the step and line-searches along it
         * instead. A speed that starts near zero (the car stops there) keeps only the penalty:
         * projected steps along an active bound make Levenberg-Marquardt crawl (measured: radius
         * shrinking on accepted steps, 12 % worse costs on the reference instances).
         */
        void build(ceres::Problem &problem, std::vector<double> &x, AugmentedLagrangianState &al,
                   double speedBoundAbove = std::numeric_limits<double>::infinity()) const;

        /**
         * \brief The same residuals for a solver of its own (TimingOptimizer's chain solver): segment i's
         * SegmentResidual over x[2i..2i+3]; sizes \e al's multipliers like build().
         */
        std::vector<std::unique_ptr<SegmentResidual>> residuals(AugmentedLagrangianState &al) const;

        /**
         * \brief The departure window's residual over x[0..1] (its multipliers follow the segments');
         * null without a variable departure.
         */
        std::unique_ptr<DepartureWindowResidual> departureResidual(const AugmentedLagrangianState &al) const;

        /**
         * \brief Lower bound of every entry of \e x (-infinity: none) under build()'s rule: speedFloor
         * for the inner node speeds that start above \e speedBoundAbove.
         */
        std::vector<double> lowerBounds(const std::vector<double> &x, double speedBoundAbove) const;

        /**
         * \brief Values g (<= 0 when satisfied, in s, m/s or m/s^2) of all inequality constraints at x, in
         * multiplier order, and their scales (vmax, amax, 1 s; g / scale is unit-free).
         */
        void evaluateConstraints(const std::vector<double> &x, std::vector<double> &g,
                                 std::vector<double> &scale) const;

        /** \brief Number of multipliers: CONSTRAINTS_PER_SEGMENT per segment (+ DEPARTURE_CONSTRAINTS). */
        std::size_t constraintCount() const
        {
            return (data_.nodeCount() - 1) * CONSTRAINTS_PER_SEGMENT + (variableDeparture_ ? DEPARTURE_CONSTRAINTS : 0);
        }

        /** \brief Whether t_0 is a variable (the car waits at the start). */
        bool variableDeparture() const { return variableDeparture_; }

        /** \brief Window margin, s: the windows the problem enforces are the chosen ones shrunk by this. */
        static constexpr double WINDOW_MARGIN = 1e-6;

    private:
        double windowLower(std::size_t i) const;
        double windowUpper(std::size_t i) const;
        /** Segment \e i's speed limit as the problem enforces it (shrunk like limits_). */
        double segmentMaxSpeed(std::size_t i) const;
        SegmentResidualSpec spec(std::size_t i) const;

        const TimingProblemData &data_;
        NodeTimeBounds bounds_;
        MotionLimits limits_;
        double speedFloor_;
        double accelWeight_, timeWeight_; ///< w_a, w_t, computed once (spec() runs per segment and outer step)
        double speedScale_;               ///< segment speed limits the problem enforces, per true limit
        bool shrinkWindows_;
        bool variableDeparture_;
    };
} // namespace lastmile::timing
