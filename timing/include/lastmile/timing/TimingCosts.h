#pragma once

#include <cmath>
#include <vector>

#include <ceres/ceres.h>

namespace lastmile::timing
{
    /*
     * The residuals of the timing problem, one functor per meaning (Ceres-examples style; they are
     * small, so they share this header). Parameters of a segment functor: t_i, t_{i+1}, v_i, v_{i+1}
     * (one scalar block each). Every functor returns false when dt <= minDuration so that Ceres
     * rejects a step that would reverse time.
     */

    /** \brief Multipliers and penalty of the augmented-Lagrangian outer loop, read by the penalty functors. */
    struct AugmentedLagrangianState
    {
        double rho{10.0};
        std::vector<double> lambda; ///< one per inequality constraint g <= 0
    };

    /** \brief Shortest segment duration the residuals accept, s. */
    constexpr double MIN_SEGMENT_DURATION = 1e-6;

    /** \brief Control speed and end accelerations of the Hermite segment (see SegmentMotion). */
    template <typename T>
    void segmentKinematics(double ds, const T &t0, const T &t1, const T &v0, const T &v1, T &c, T &aStart, T &aEnd)
    {
        const T dt = t1 - t0;
        c = 3.0 * ds / dt - v0 - v1;
        aStart = 2.0 * (c - v0) / dt;
        aEnd = 2.0 * (v1 - c) / dt;
    }

    /** \brief Augmented-Lagrangian residual of g <= 0: sqrt(rho) max(0, g + lambda / rho). */
    template <typename T>
    T augmentedLagrangianResidual(const T &g, double lambda, double rho)
    {
        const T shifted = g + lambda / rho;
        if (shifted > T(0.0))
            return std::sqrt(rho) * shifted;
        return T(0.0);
    }

    /** \brief sqrt(2 w_t) (t_{n-1} - t_0): half its square is the time cost w_t T^2. */
    struct TraversalTimeCost
    {
        TraversalTimeCost(double startTime, double timeWeight) : t0_(startTime), scale_(std::sqrt(2.0 * timeWeight)) {}

        template <typename T>
        bool operator()(const T *tLast, T *residual) const
        {
            residual[0] = scale_ * (tLast[0] - t0_);
            return true;
        }

        static ceres::CostFunction *create(double startTime, double timeWeight)
        {
            return new ceres::AutoDiffCostFunction<TraversalTimeCost, 1, 1>(
                new TraversalTimeCost(startTime, timeWeight));
        }

    private:
        double t0_, scale_;
    };

    /** \brief sqrt(w_a) (a_start, a_end) of a segment: half the squares sum to w_a (a_s^2 + a_e^2) / 2. */
    struct AccelerationCost
    {
        AccelerationCost(double ds, double accelWeight) : ds_(ds), scale_(std::sqrt(accelWeight)) {}

        template <typename T>
        bool operator()(const T *t0, const T *t1, const T *v0, const T *v1, T *residual) const
        {
            if (t1[0] - t0[0] <= T(MIN_SEGMENT_DURATION))
                return false;
            T c, as, ae;
            segmentKinematics(ds_, t0[0], t1[0], v0[0], v1[0], c, as, ae);
            residual[0] = scale_ * as;
            residual[1] = scale_ * ae;
            return true;
        }

        static ceres::CostFunction *create(double ds, double accelWeight)
        {
            return new ceres::AutoDiffCostFunction<AccelerationCost, 2, 1, 1, 1, 1>(
                new AccelerationCost(ds, accelWeight));
        }

    private:
        double ds_, scale_;
    };

    /**
     * \brief The speed limit inside a segment: the middle control speed c in [floor, vmax]
     * (with the node speeds' bounds this bounds the whole speed curve), normalised by vmax.
     */
    struct SpeedLimitPenalty
    {
        SpeedLimitPenalty(double ds, double floor, double vmax, const AugmentedLagrangianState *al, std::size_t index)
            : ds_(ds), floor_(floor), vmax_(vmax), al_(al), index_(index)
        {
        }

        template <typename T>
        bool operator()(const T *t0, const T *t1, const T *v0, const T *v1, T *residual) const
        {
            if (t1[0] - t0[0] <= T(MIN_SEGMENT_DURATION))
                return false;
            T c, as, ae;
            segmentKinematics(ds_, t0[0], t1[0], v0[0], v1[0], c, as, ae);
            residual[0] = augmentedLagrangianResidual((floor_ - c) / vmax_, al_->lambda[index_], al_->rho);
            residual[1] = augmentedLagrangianResidual((c - vmax_) / vmax_, al_->lambda[index_ + 1], al_->rho);
            return true;
        }

        static ceres::CostFunction *create(double ds, double floor, double vmax, const AugmentedLagrangianState *al,
                                           std::size_t index)
        {
            return new ceres::AutoDiffCostFunction<SpeedLimitPenalty, 2, 1, 1, 1, 1>(
                new SpeedLimitPenalty(ds, floor, vmax, al, index));
        }

    private:
        double ds_, floor_, vmax_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
    };

    /** \brief |a_start| <= amax and |a_end| <= amax of a segment (acceleration is linear in between). */
    struct AccelerationLimitPenalty
    {
        AccelerationLimitPenalty(double ds, double amax, const AugmentedLagrangianState *al, std::size_t index)
            : ds_(ds), amax_(amax), al_(al), index_(index)
        {
        }

        template <typename T>
        bool operator()(const T *t0, const T *t1, const T *v0, const T *v1, T *residual) const
        {
            if (t1[0] - t0[0] <= T(MIN_SEGMENT_DURATION))
                return false;
            T c, as, ae;
            segmentKinematics(ds_, t0[0], t1[0], v0[0], v1[0], c, as, ae);
            const T g[4] = {as / amax_ - 1.0, -as / amax_ - 1.0, ae / amax_ - 1.0, -ae / amax_ - 1.0};
            for (std::size_t k = 0; k < 4; ++k)
                residual[k] = augmentedLagrangianResidual(g[k], al_->lambda[index_ + k], al_->rho);
            return true;
        }

        static ceres::CostFunction *create(double ds, double amax, const AugmentedLagrangianState *al,
                                           std::size_t index)
        {
            return new ceres::AutoDiffCostFunction<AccelerationLimitPenalty, 4, 1, 1, 1, 1>(
                new AccelerationLimitPenalty(ds, amax, al, index));
        }

    private:
        double ds_, amax_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
    };

    /**
     * \brief t_i inside its chosen window [lower, upper] (the safe intervals), as penalties: Ceres'
     * own bounds are projected onto the trust-region step, which stalls when many are active.
     */
    struct SafeIntervalBounds
    {
        SafeIntervalBounds(double lower, double upper, const AugmentedLagrangianState *al, std::size_t index)
            : lower_(lower), upper_(upper), al_(al), index_(index)
        {
        }

        template <typename T>
        bool operator()(const T *t, T *residual) const
        {
            residual[0] = augmentedLagrangianResidual(lower_ - t[0], al_->lambda[index_], al_->rho);
            residual[1] = augmentedLagrangianResidual(t[0] - upper_, al_->lambda[index_ + 1], al_->rho);
            return true;
        }

        static ceres::CostFunction *create(double lower, double upper, const AugmentedLagrangianState *al,
                                           std::size_t index)
        {
            return new ceres::AutoDiffCostFunction<SafeIntervalBounds, 2, 1>(
                new SafeIntervalBounds(lower, upper, al, index));
        }

    private:
        double lower_, upper_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
    };

    /** \brief A node speed in [floor, vmax], normalised by vmax. */
    struct NodeSpeedBounds
    {
        NodeSpeedBounds(double floor, double vmax, const AugmentedLagrangianState *al, std::size_t index)
            : floor_(floor), vmax_(vmax), al_(al), index_(index)
        {
        }

        template <typename T>
        bool operator()(const T *v, T *residual) const
        {
            residual[0] = augmentedLagrangianResidual((floor_ - v[0]) / vmax_, al_->lambda[index_], al_->rho);
            residual[1] = augmentedLagrangianResidual((v[0] - vmax_) / vmax_, al_->lambda[index_ + 1], al_->rho);
            return true;
        }

        static ceres::CostFunction *create(double floor, double vmax, const AugmentedLagrangianState *al,
                                           std::size_t index)
        {
            return new ceres::AutoDiffCostFunction<NodeSpeedBounds, 2, 1>(new NodeSpeedBounds(floor, vmax, al, index));
        }

    private:
        double floor_, vmax_;
        const AugmentedLagrangianState *al_;
        std::size_t index_;
    };
} // namespace lastmile::timing
