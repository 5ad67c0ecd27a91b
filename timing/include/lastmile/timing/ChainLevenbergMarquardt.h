#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>

namespace lastmile::timing
{
    /**
     * \brief Ceres' trust-region Levenberg-Marquardt (Ceres 2.1, default trust-region options, no Jacobi
     * scaling) for a chain of residual blocks, the timing problem's shape: block i depends on
     * x[2i..2i+3] = (t_i, v_i, t_{i+1}, v_{i+1}) (the last block on x[2i..2i+2], v_{n-1} is fixed), so the
     * damped normal equations are banded (half-bandwidth 3) and a banded Cholesky solves them.
     * TimingOptimizer uses it for SubproblemSolver::ChainLevenbergMarquardt.
     *
     * The free variables are x[2..2n-2] (node 0 and v_{n-1} fixed), or x[0..2n-2] with a departure
     * residual (a car that waits at the start: t_0 is free, v_0 stays in the band with a zero Jacobian
     * column, its step is exactly 0). Every rule that decides the iterates is Ceres': the step solves
     * (J^T J + diag(J^T J) / radius) dx = -J^T r with the diagonal clamped to [1e-6, 1e32] and kept after a
     * rejected step; a step is invalid when its model decrease is not positive (5 in a row end the solve),
     * accepted when the decrease ratio exceeds 1e-3; the radius grows by 1 / max(1/3, 1 - (2 q - 1)^3)
     * after an accepted step and shrinks by 2, 4, 8, ... after rejected ones; with bounds the step is
     * projected and line-searched (Armijo, sufficient decrease 1e-4, bisection, at most 20 tries); the
     * function and parameter tolerances end the solve without taking the step. What differs is only the
     * arithmetic order (banded Cholesky in the natural order instead of CHOLMOD after AMD), and nothing
     * is allocated or re-analysed per solve.
     *
     * Errors: the constructor throws std::invalid_argument for blocks of another shape; solve() never
     * throws: a point a residual rejects (Evaluate() false, or a non-finite cost) ends it, and x keeps
     * the last accepted point.
     */
    class ChainLevenbergMarquardt
    {
    public:
        /** \brief Residual rows of every chain block (SegmentResidual::residualCount()). */
        static constexpr int RESIDUALS = 7;

        /**
         * \e blocks: block i over the parameter blocks (x[2i], x[2i+1]) and (x[2i+2], x[2i+3]), RESIDUALS
         * rows; the last one's second parameter block is x[2n-2] alone. \e lower: lower bound of every x
         * entry (-infinity: none; size 2n), as TimingProblemBuilder::lowerBounds(). \e departure: one row
         * over (x[0], x[1]) when t_0 is free, null when node 0 is fixed. The residuals are evaluated, not
         * copied: what they read (e.g. the multipliers) may change between solves.
         * \throws std::invalid_argument when a block, \e departure or \e lower has another shape
         */
        ChainLevenbergMarquardt(std::vector<std::unique_ptr<ceres::CostFunction>> blocks, std::vector<double> lower,
                                std::unique_ptr<ceres::CostFunction> departure);

        /**
         * \brief Minimises half the squared residual norm from \e x (size 2n; projected onto the bounds,
         * updated in place) in at most \e maxIterations iterations; returns Ceres' iteration count
         * (Solver::Summary::iterations.size(): iteration 0 included, a discarded last step not).
         */
        int solve(std::vector<double> &x, int maxIterations, double functionTolerance, double gradientTolerance);

    private:
        /** \brief Ceres' trust region: radius and the factor of the next shrink. */
        struct TrustRegion
        {
            double radius;
            double decreaseFactor;
            bool reuseDiagonal; ///< the damping diagonal of the last Jacobian is still in use
        };
        enum class StepResult
        {
            Accepted,
            Rejected, ///< the radius shrank (also after an invalid step)
            Stop      ///< a tolerance met, too many invalid steps, or a point a residual rejects
        };

        /** \brief One Levenberg-Marquardt iteration from x (cost, |z|, the region updated). */
        StepResult iterate(std::vector<double> &x, double &cost, double &zNorm, TrustRegion &region,
                           double functionTolerance, int &invalidSteps);
        void project(double *z) const;
        double norm(const double *z) const;
        double distance(const double *a, const double *b) const;
        /** \brief Ceres' gradient measure |z - P(z - g)|_inf (P: projection onto the bounds). */
        double projectedGradientNorm(const double *z) const;
        /**
         * \brief Cost 0.5 |r|^2 at x; with \e jacobian also the residuals, the per-block Jacobians (7 x 4,
         * fixed columns zero), the gradient J^T r and the squared column norms. False when a block rejects x.
         */
        bool evaluate(const double *x, double &cost, bool jacobian);
        /** \brief Block i's residuals (and with \e jacobian its 7 x 4 Jacobian, gradient and column norms). */
        bool evaluateBlock(std::size_t i, const double *x, double &cost, bool jacobian);
        void evaluateDeparture(const double *x, double &cost, bool jacobian);
        /** \brief The free variable of column c of block i's Jacobian, or -1 when it is fixed. */
        std::ptrdiff_t freeIndex(std::size_t block, int column) const;
        /**
         * \brief step_ = -(J^T J + diagonal_ / radius)^{-1} J^T r; returns the model decrease
         * -(J dx).(r + J dx / 2), or NaN when the factorisation fails.
         */
        double computeStep(double radius);
        /** \brief band_[4 k + d] = A(k, k + d) of the damped normal matrix, d = 0..3. */
        void assembleNormalEquations(double radius);
        /** \brief In place: band_[4 k + d] becomes L(k + d, k) (A = L L^T); false on a non-positive pivot. */
        bool factorBand();
        /** \brief step_ = -A^{-1} gradient_ from the factor; false when a component is not finite. */
        bool substitute();
        /** \brief -(J step).(r + J step / 2) at the current point. */
        double modelDecrease() const;
        /** \brief Cost at P(x + alpha step) (written to candidate_), or infinity when it cannot be evaluated. */
        double trialCost(const std::vector<double> &x, double alpha);
        /**
         * \brief Ceres' projected Armijo line search along step_ from alpha = 1, halving; scales step_ by the
         * accepted alpha (unchanged when none is) and leaves the candidate P(x + step_) in candidate_.
         */
        double lineSearch(const std::vector<double> &x, double cost);

        std::vector<std::unique_ptr<ceres::CostFunction>> blocks_;
        std::unique_ptr<ceres::CostFunction> departure_;
        std::size_t segments_;
        std::ptrdiff_t offset_; ///< x index of the first free variable: 2, or 0 when t_0 is free
        std::size_t free_;
        double departureResidual_{0.0}, departureJacobian_{0.0}; ///< the departure row at the current point
        std::vector<double> lower_;
        bool bounded_{false};
        std::vector<double> residuals_, jacobian_, gradient_, columnNorm_, diagonal_, band_, step_, candidate_;
    };
} // namespace lastmile::timing
