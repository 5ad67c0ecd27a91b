#pragma once

#include <vector>

#include <ceres/solver.h>
#include <ceres/types.h>

#include "lastmile/timing/TimingProblemData.h"

namespace lastmile::timing
{
    /** \brief What solves each augmented-Lagrangian subproblem. */
    enum class SubproblemSolver
    {
        Ceres, ///< ceres::Solve on the Problem of TimingProblemBuilder::build() (the default)
        /**
         * Ceres' Levenberg-Marquardt (same step, trust-region rule, tolerances and projected line search
         * for the speed bounds) written out for this problem's shape: segment i's residuals couple only
         * nodes i and i + 1, so the damped normal equations are banded (half-bandwidth 3) and a banded
         * Cholesky solves them. Ceres' own per-Solve preprocessing (~25 us) and per-iteration machinery
         * (~45 us at 50 nodes, 40 % of it CHOLMOD on a 97-variable system) were most of plan()'s time.
         * Opt-in: same iterates as Ceres up to rounding, about 3x faster overall (docs/timing.md).
         * The solver is the class ChainLevenbergMarquardt (ChainLevenbergMarquardt.h).
         */
        ChainLevenbergMarquardt
    };

    /** \brief Settings of the augmented-Lagrangian solve. */
    struct TimingOptimizerOptions
    {
        /** Ceres by default (the project's optimiser); ChainLevenbergMarquardt where plan() time matters. */
        SubproblemSolver solver{SubproblemSolver::Ceres};
        int maxOuterIterations{20};  ///< multiplier updates
        int maxInnerIterations{40};  ///< Levenberg-Marquardt iterations of the first subproblem
        int warmInnerIterations{40}; ///< Levenberg-Marquardt iterations of each later (warm-started) subproblem
        /**
         * rho_0 of each run; every run starts from the given timing and the best accepted result wins.
         * 3 (was 1): fewer weak-penalty subproblems (50 / 5: 57 -> 47 iterations, same costs); 10 lost
         * cost at 20 nodes / 10 obstacles.
         */
        std::vector<double> initialPenalties{3.0, 100.0};
        /** Skip the remaining start penalties once a run converged (within the outer-iteration limit). */
        bool stopAtFirstConverged{true};
        double penaltyGrowth{10.0}; ///< rho *= growth when the violation does not drop 4x
        double maxPenalty{1e9};
        double violationReduction{0.25}; ///< rho grows unless the violation falls below this fraction of the last
        /** Normalised violation at which the outer loop may stop (the acceptance threshold, half the margin). */
        double feasibilityTolerance{5e-7};
        double costTolerance{1e-6}; ///< relative cost change at which the outer loop may stop
        /** Relative margin by which the solver stays inside the true limits (so rounding cannot break them). */
        double limitMargin{1e-6};
        /**
         * Ceres' function tolerance of the first subproblem; each later one is the square of the
         * normalised violation the previous subproblem left, clamped to [\e innerFunctionTolerance,
         * \e firstFunctionTolerance] (inexact augmented Lagrangian: while the constraints are far from
         * met the multipliers are far from right, so solving their subproblem exactly is wasted work).
         * Was a fixed 10x tightening per outer iteration: 50 / 5 47 -> 39 LM iterations, same costs.
         */
        double firstFunctionTolerance{1e-6};
        double innerFunctionTolerance{1e-10};
        /**
         * Ceres' gradient tolerance of every subproblem (max-norm of the projected gradient of the
         * penalised cost), in both subproblem solvers. A subproblem that ends on it ends before computing
         * a step, while the function tolerance ends it after computing and evaluating one that is then
         * discarded. 1e-4 (2026-12-17; was 1e-12, i.e. never): LM iterations over the 12 benchmark sizes
         * 649 -> 576; over 1500 random plan() instances the same statuses and costs within +5.3e-6
         * relative (median +1.4e-8).
         */
        double gradientTolerance{1e-4};
        /**
         * Node speeds that start above this fraction of vmax get their lower limit as a bound (projected step
         * and line search; the rest keep it as a penalty); see TimingProblemBuilder::build(). Infinity: none.
         * 0.05 gave the same benchmark figures but changed a closed-loop robustness run (3x noise) from
         * safe to a collision; 0.5 keeps the benchmark figures and that run safe.
         */
        double speedBoundAbove{0.5};
        /** SubproblemSolver::Ceres only: up to this many nodes DENSE_NORMAL_CHOLESKY, above SPARSE_NORMAL_CHOLESKY. */
        int denseNodeLimit{10};
        ceres::SparseLinearAlgebraLibraryType sparseLibrary{ceres::SUITE_SPARSE};
    };

    /** \brief The optimiser's raw result (not yet verified). */
    struct OptimizationOutcome
    {
        std::vector<double> t;
        std::vector<double> v;
        double cost{0.0};
        double maxViolation{0.0}; ///< largest normalised constraint value (<= 0 when feasible)
        int outerIterations{0};
        int ceresIterations{0}; ///< Levenberg-Marquardt iterations (iteration 0 of every subproblem included)
        bool converged{false};
    };

    /**
     * \brief Minimises w_t T^2 + w_a sum a^2 over (t, v) for a fixed interval sequence, from a feasible
     * start (the layered search's timing): Levenberg-Marquardt (Ceres' or its banded copy, see
     * SubproblemSolver) solves each augmented-Lagrangian subproblem (bounds exact, the rest as
     * penalties), the multipliers are updated lambda <- max(0, lambda + rho g) and rho grows while the
     * violation does not shrink. The problem is built once and re-solved.
     *
     * Errors: optimize() throws nothing of its own; it reports through the OptimizationOutcome
     * (converged, maxViolation), which TimingPlanner verifies before using it. Its input is
     * TimingPlanner's, already checked there.
     */
    class TimingOptimizer
    {
    public:
        explicit TimingOptimizer(const TimingOptimizerOptions &options = {});

        OptimizationOutcome optimize(const TimingProblemData &data, const NodeTimeBounds &bounds, std::vector<double> t,
                                     std::vector<double> v) const;

        const TimingOptimizerOptions &options() const { return options_; }

    private:
        OptimizationOutcome solveAugmentedLagrangian(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                                     const std::vector<double> &t, const std::vector<double> &v,
                                                     double rho0) const;
        ceres::Solver::Options solverOptions(std::size_t nodeCount) const;

        TimingOptimizerOptions options_;
    };
} // namespace lastmile::timing
