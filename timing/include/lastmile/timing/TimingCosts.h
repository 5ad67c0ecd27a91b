#pragma once

#include <cstddef>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

namespace lastmile::timing
{
    /** \brief Multipliers and penalty of the augmented-Lagrangian outer loop, read by SegmentResidual. */
    struct AugmentedLagrangianState
    {
        double rho{10.0};
        std::vector<double> lambda; ///< one per inequality constraint g <= 0 (normalised by its scale)
    };

    /** \brief Shortest segment duration the residuals accept, s. */
    constexpr double MIN_SEGMENT_DURATION = 1e-6;

    /**
     * \brief Inequality constraints per segment i, in multiplier order: control speed >= floor, <= vmax;
     * start acceleration <= amax, >= -amax; end acceleration <= amax, >= -amax; t_{i+1} >= window
     * lower, <= window upper; v_{i+1} >= floor, <= vmax (the last two unused on the last segment).
     */
    constexpr std::size_t CONSTRAINTS_PER_SEGMENT = 10;

    /**
     * \brief Constraints of a variable departure (a car that waits at the start), after the segments'
     * in multiplier order: t_0 >= departure window lower, t_0 <= departure window upper (the latest
     * departure: the start pose's safe interval ends).
     */
    constexpr std::size_t DEPARTURE_CONSTRAINTS = 2;

    /** \brief Control speed and end accelerations of the Hermite segment (see SegmentMotion). */
    template <typename T>
    void segmentKinematics(double ds, const T &t0, const T &t1, const T &v0, const T &v1, T &c, T &aStart, T &aEnd)
    {
        const T dt = t1 - t0;
        c = 3.0 * ds / dt - v0 - v1;
        aStart = 2.0 * (c - v0) / dt;
        aEnd = 2.0 * (v1 - c) / dt;
    }

    /** \brief What a SegmentResidual enforces besides the segment's own limits. */
    struct SegmentResidualSpec
    {
        double ds{1.0};          ///< segment length, m
        double accelWeight{0.0}; ///< w_a
        double speedFloor{0.0};  ///< m/s, lower bound of the control and node speeds
        double maxSpeed{1.0};    ///< m/s (the limit the solver aims at)
        double endMaxSpeed{1.0}; ///< m/s, upper bound of v_{i+1}: the lower of this segment's and the next's
        double maxAccel{1.0};    ///< m/s^2
        double windowLower{0.0}; ///< s, window of t_{i+1}
        double windowUpper{0.0}; ///< s
        bool last{false};        ///< true: v_{i+1} = 0 is fixed and the residual carries the time cost
        double startTime{0.0};   ///< s, for the time cost (last only); the wait at the start counts
        double timeWeight{0.0};  ///< w_t (last only)
        double dwell{0.0};       ///< s, standstill at node i before the segment is driven (after a cusp)
        bool startAtRest{false}; ///< v_i = 0 is fixed (node i is a cusp): its Jacobian column is zero
        bool endAtRest{false};   ///< v_{i+1} = 0 is fixed (a cusp, or the last node): no speed pair
    };

    /**
     * \brief The constraint values of one segment in multiplier order, in their own units (s, m/s,
     * m/s^2; <= 0 when satisfied), their gradients with respect to (t_i, v_i, t_{i+1}, v_{i+1}) (when
     * \e dg is not null) and their natural scales (the speed limit, amax, 1 s). The motion lasts t_{i+1} - t_i -
     * dwell. Returns the number of constraints (8 when the segment ends at rest, else 10).
     */
    int segmentConstraints(const SegmentResidualSpec &spec, double t0, double v0, double t1, double v1, double g[10],
                           double (*dg)[4], double scale[10]);

    /**
     * \brief Every residual of segment i in one block with analytic derivatives: the acceleration
     * cost sqrt(w_a) (a_start, a_end), the augmented-Lagrangian penalties
     * sqrt(rho) max(0, g + lambda / rho) of the segment's speed and acceleration limits and of node
     * i + 1's window and speed range (two opposite bounds per residual, see residualCount()), and on
     * the last segment the time cost sqrt(2 w_t) (t_{n-1} - startTime).
     *
     * Parameter blocks: (t_i, v_i) and (t_{i+1}, v_{i+1}), or (t_{i+1}) alone on the last segment.
     * One block per segment (instead of one per term) keeps Ceres' per-block overhead small, and
     * analytic Jacobians avoid autodiff's jets. Evaluate() returns false when dt <= MIN_SEGMENT_DURATION
     * so that Ceres rejects a step that would reverse time.
     */
    class SegmentResidual : public ceres::CostFunction
    {
    public:
        /** \e al must outlive the residual; its multipliers from \e index on belong to this segment. */
        SegmentResidual(const SegmentResidualSpec &spec, const AugmentedLagrangianState *al, std::size_t index);

        bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

        /**
         * \brief Residuals: 2 cost + 4 penalty pairs (control speed, start and end acceleration, window)
         * + (the speed pair, or the time cost on the last segment). A pair of opposite bounds shares one
         * residual sqrt(rho) |(max(0, g_lo + lambda_lo / rho), max(0, g_hi + lambda_hi / rho))|: its
         * square is the same penalty, and the Jacobian is exact whenever at most one of the two is
         * active (always, in practice); 7 rows instead of 12 make Ceres' per-row work smaller.
         */
        static int residualCount(bool /*last*/) { return 7; }

    private:
        SegmentResidualSpec spec_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
        double sqrtAccelWeight_, sqrtTimeWeight_, invSpeed_, invEndSpeed_, invAccel_; ///< precomputed once per segment
        /**
         * sqrt(rho) and 1 / rho of the last rho seen (rho changes a few times per run, Evaluate() runs
         * thousands of times). Evaluate() updates them, so one SegmentResidual must not be evaluated by two
         * threads at once: fine for Ceres, which evaluates a residual block from one thread at a time, as
         * long as the residual is not shared between residual blocks of a multi-threaded solve (the
         * builder makes one per block; the optimiser solves with one thread).
         */
        mutable double rho_{1.0}, sqrtRho_{1.0}, invRho_{1.0};
    };

    /**
     * \brief The departure window of a car that waits at the start, windowLower <= t_0 <= windowUpper,
     * as one augmented-Lagrangian residual of the pair form SegmentResidual uses (multipliers
     * \e index, \e index + 1 of \e al, in s). Parameter block: node 0's (t_0, v_0); v_0 is held at 0
     * by the solver (its derivative here is 0).
     */
    class DepartureWindowResidual : public ceres::SizedCostFunction<1, 2>
    {
    public:
        /** \e al must outlive the residual. */
        DepartureWindowResidual(double windowLower, double windowUpper, const AugmentedLagrangianState *al,
                                std::size_t index);

        bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

    private:
        double windowLower_, windowUpper_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
    };
} // namespace lastmile::timing
