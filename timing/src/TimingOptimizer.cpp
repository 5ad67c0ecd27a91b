#include "lastmile/timing/TimingOptimizer.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "lastmile/timing/TimingProblemBuilder.h"

namespace lastmile::timing
{
    namespace
    {
        std::vector<double> interleave(const std::vector<double> &t, const std::vector<double> &v)
        {
            std::vector<double> x(2 * t.size());
            for (std::size_t i = 0; i < t.size(); ++i)
            {
                x[2 * i] = t[i];
                x[2 * i + 1] = v[i];
            }
            x.back() = 0.0; // v_{n-1}: the car arrives at rest
            return x;
        }

        void split(const std::vector<double> &x, std::vector<double> &t, std::vector<double> &v)
        {
            const std::size_t n = x.size() / 2;
            t.resize(n);
            v.resize(n);
            for (std::size_t i = 0; i < n; ++i)
            {
                t[i] = x[2 * i];
                v[i] = x[2 * i + 1];
            }
        }

        /**
         * Ceres' trust-region Levenberg-Marquardt (Ceres 2.1, default trust-region options, no Jacobi
         * scaling) for a chain of SegmentResiduals: segment i's residual depends on x[2i..2i+3] = (t_i, v_i,
         * t_{i+1}, v_{i+1}), and the free variables are x[2..2n-2] (node 0 and v_{n-1} are fixed), or
         * x[0..2n-2] when the car waits at the start: then t_0 is free too, with its departure window's
         * residual, and v_0 = 0 stays in the band with a zero Jacobian column (its step is exactly 0). Every
         * rule that decides the iterates is Ceres': the step solves (J^T J + diag(J^T J) / radius) dx = -J^T r
         * with the diagonal clamped to [1e-6, 1e32] and kept after a rejected step; a step is invalid when
         * its model decrease is not positive, accepted when the decrease ratio exceeds 1e-3; the radius
         * grows by 1 / max(1/3, 1 - (2 q - 1)^3) after an accepted step and shrinks by 2, 4, 8, ... after
         * rejected ones; with bounds the step is projected and line-searched (Armijo, sufficient decrease
         * 1e-4, bisection, at most 20 tries); the function tolerance ends the solve without taking the
         * step. What differs is only the arithmetic order (banded Cholesky in the natural order instead of
         * CHOLMOD after AMD), and nothing is allocated or re-analysed per solve.
         */
        class ChainLevenbergMarquardt
        {
        public:
            /**
             * \e lower: lower bound of every x entry (-infinity: none), as TimingProblemBuilder::lowerBounds();
             * \e departure: the departure window's residual when t_0 is free (null: node 0 is fixed).
             */
            ChainLevenbergMarquardt(std::vector<std::unique_ptr<SegmentResidual>> residuals, std::vector<double> lower,
                                    std::unique_ptr<DepartureWindowResidual> departure)
                : blocks_(std::move(residuals)), departure_(std::move(departure)), segments_(blocks_.size()),
                  offset_(departure_ ? 0 : 2), free_(2 * segments_ + 1 - offset_),
                  lower_(lower.begin() + offset_, lower.begin() + offset_ + free_), residuals_(RESIDUALS * segments_),
                  jacobian_(RESIDUALS * 4 * segments_), gradient_(free_), columnNorm_(free_), diagonal_(free_),
                  band_(4 * free_), step_(free_), candidate_(2 * segments_ + 2)
            {
                bounded_ = std::any_of(lower_.begin(), lower_.end(), [](double b) { return std::isfinite(b); });
            }

            /** Minimises half the squared residual norm from \e x (in place); returns Ceres' iteration count. */
            int solve(std::vector<double> &x, int maxIterations, double functionTolerance, double gradientTolerance)
            {
                double *z = x.data() + offset_; // the free variables
                project(z);
                double cost = 0.0;
                if (!evaluate(x.data(), cost, true))
                    return 0;
                double radius = 1e4, decreaseFactor = 2.0;
                bool reuseDiagonal = false, successful = true;
                int iteration = 0, invalidSteps = 0;
                double zNorm = bounded_ ? norm(z) : -1.0; // Ceres sets it at iteration 0 only with bounds
                while (true)
                {
                    // Ceres' checks after each finished iteration (it is then counted).
                    if (iteration >= maxIterations || (successful && projectedGradientNorm(z) <= gradientTolerance) ||
                        radius <= 1e-32)
                        break;
                    ++iteration;
                    successful = false;
                    if (!reuseDiagonal)
                        for (std::size_t k = 0; k < free_; ++k)
                            diagonal_[k] = std::clamp(columnNorm_[k], 1e-6, 1e32);
                    reuseDiagonal = true;
                    const double modelDecrease = computeStep(radius);
                    if (!(modelDecrease > 0.0))
                    {
                        if (++invalidSteps >= 5)
                            return iteration;
                        radius /= decreaseFactor;
                        decreaseFactor *= 2.0;
                        continue;
                    }
                    invalidSteps = 0;
                    const double candidateCost = bounded_ ? lineSearch(x, cost) : trialCost(x, 1.0);
                    if (distance(z, candidate_.data() + offset_) <=
                            PARAMETER_TOLERANCE * (zNorm + PARAMETER_TOLERANCE) ||
                        std::abs(cost - candidateCost) <= functionTolerance * cost)
                        return iteration; // Ceres stops here without taking the step or counting it
                    const double quality =
                        candidateCost == INFINITY ? -INFINITY : (cost - candidateCost) / modelDecrease;
                    if (quality > 1e-3)
                    {
                        std::copy(candidate_.begin() + offset_, candidate_.begin() + offset_ + free_, z);
                        zNorm = norm(z);
                        if (!evaluate(x.data(), cost, true))
                            return iteration;
                        radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
                        decreaseFactor = 2.0;
                        reuseDiagonal = false;
                        successful = true;
                    }
                    else
                    {
                        radius /= decreaseFactor;
                        decreaseFactor *= 2.0;
                    }
                }
                return iteration + 1;
            }

        private:
            static constexpr int RESIDUALS = 7; // SegmentResidual::residualCount()
            static constexpr double PARAMETER_TOLERANCE = 1e-12;

            void project(double *z) const
            {
                if (bounded_)
                    for (std::size_t k = 0; k < free_; ++k)
                        z[k] = std::max(z[k], lower_[k]);
            }

            double norm(const double *z) const
            {
                double sum = 0.0;
                for (std::size_t k = 0; k < free_; ++k)
                    sum += z[k] * z[k];
                return std::sqrt(sum);
            }

            double distance(const double *a, const double *b) const
            {
                double sum = 0.0;
                for (std::size_t k = 0; k < free_; ++k)
                    sum += (a[k] - b[k]) * (a[k] - b[k]);
                return std::sqrt(sum);
            }

            /** Ceres' gradient measure |z - P(z - g)|_inf (P: projection onto the bounds). */
            double projectedGradientNorm(const double *z) const
            {
                double worst = 0.0;
                for (std::size_t k = 0; k < free_; ++k)
                    worst = std::max(worst, std::abs(z[k] - std::max(z[k] - gradient_[k], lower_[k])));
                return worst;
            }

            /**
             * Cost 0.5 |r|^2 at x; with \e jacobian also the residuals, the per-segment Jacobians (7 x 4, fixed
             * columns zero), the gradient J^T r and the squared column norms. False when a segment rejects x.
             */
            bool evaluate(const double *x, double &cost, bool jacobian)
            {
                cost = 0.0;
                if (jacobian)
                {
                    std::fill(gradient_.begin(), gradient_.end(), 0.0);
                    std::fill(columnNorm_.begin(), columnNorm_.end(), 0.0);
                }
                double local[RESIDUALS], jStart[2 * RESIDUALS], jEnd[2 * RESIDUALS];
                for (std::size_t i = 0; i < segments_; ++i)
                {
                    const double *parameters[2] = {x + 2 * i, x + 2 * i + 2};
                    double *r = jacobian ? &residuals_[RESIDUALS * i] : local;
                    double *jacobians[2] = {i > 0 || departure_ ? jStart : nullptr, jEnd};
                    if (!blocks_[i]->Evaluate(parameters, r, jacobian ? jacobians : nullptr))
                        return false;
                    double blockCost = 0.0;
                    for (int row = 0; row < RESIDUALS; ++row)
                        blockCost += r[row] * r[row];
                    cost += 0.5 * blockCost;
                    if (!jacobian)
                        continue;
                    // Columns of x[2i..2i+3]; the first two are fixed for i = 0 (t_0 is free when the car waits),
                    // the last one for the last segment.
                    const bool last = i + 1 == segments_;
                    double *J = &jacobian_[RESIDUALS * 4 * i];
                    for (int row = 0; row < RESIDUALS; ++row)
                    {
                        J[4 * row + 0] = i > 0 || departure_ ? jStart[2 * row] : 0.0;
                        J[4 * row + 1] = i > 0 ? jStart[2 * row + 1] : 0.0;
                        J[4 * row + 2] = last ? jEnd[row] : jEnd[2 * row];
                        J[4 * row + 3] = last ? 0.0 : jEnd[2 * row + 1];
                    }
                    for (int c = 0; c < 4; ++c)
                    {
                        const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(2 * i) - offset_ + c;
                        if (k < 0 || k >= static_cast<std::ptrdiff_t>(free_))
                            continue;
                        double g = 0.0, sq = 0.0;
                        for (int row = 0; row < RESIDUALS; ++row)
                        {
                            g += J[4 * row + c] * r[row];
                            sq += J[4 * row + c] * J[4 * row + c];
                        }
                        gradient_[static_cast<std::size_t>(k)] += g;
                        columnNorm_[static_cast<std::size_t>(k)] += sq;
                    }
                }
                if (departure_)
                {
                    const double *parameters[1] = {x};
                    double jRow[2], r = 0.0;
                    double *jacobians[1] = {jRow};
                    departure_->Evaluate(parameters, &r, jacobian ? jacobians : nullptr);
                    cost += 0.5 * r * r;
                    if (jacobian)
                    {
                        departureResidual_ = r;
                        departureJacobian_ = jRow[0];
                        gradient_[0] += jRow[0] * r;
                        columnNorm_[0] += jRow[0] * jRow[0];
                    }
                }
                return std::isfinite(cost);
            }

            /**
             * step_ = -(J^T J + diagonal_ / radius)^{-1} J^T r by banded Cholesky (half-bandwidth 3); returns
             * the model decrease -(J dx).(r + J dx / 2), or NaN when the factorisation fails.
             */
            double computeStep(double radius)
            {
                // band_[4 k + d] = A(k, k + d) of the damped normal matrix, d = 0..3.
                std::fill(band_.begin(), band_.end(), 0.0);
                for (std::size_t i = 0; i < segments_; ++i)
                {
                    const double *J = &jacobian_[RESIDUALS * 4 * i];
                    for (int a = 0; a < 4; ++a)
                    {
                        const std::ptrdiff_t ka = static_cast<std::ptrdiff_t>(2 * i) - offset_ + a;
                        if (ka < 0 || ka >= static_cast<std::ptrdiff_t>(free_))
                            continue;
                        for (int b = a; b < 4; ++b)
                        {
                            if (ka + (b - a) >= static_cast<std::ptrdiff_t>(free_))
                                continue;
                            double sum = 0.0;
                            for (int row = 0; row < RESIDUALS; ++row)
                                sum += J[4 * row + a] * J[4 * row + b];
                            band_[4 * static_cast<std::size_t>(ka) + static_cast<std::size_t>(b - a)] += sum;
                        }
                    }
                }
                if (departure_) // its one row touches t_0 (free variable 0) only
                    band_[0] += departureJacobian_ * departureJacobian_;
                for (std::size_t k = 0; k < free_; ++k)
                    band_[4 * k] += diagonal_[k] / radius;
                // In place: band_[4 k + d] becomes L(k + d, k) (L lower triangular, A = L L^T).
                for (std::size_t k = 0; k < free_; ++k)
                {
                    double pivot = band_[4 * k];
                    for (std::size_t j = k >= 3 ? k - 3 : 0; j < k; ++j)
                        pivot -= band_[4 * j + (k - j)] * band_[4 * j + (k - j)];
                    if (!(pivot > 0.0) || !std::isfinite(pivot))
                        return NAN;
                    const double lkk = std::sqrt(pivot);
                    band_[4 * k] = lkk;
                    for (std::size_t d = 1; d < 4 && k + d < free_; ++d)
                    {
                        // L(k + d, k) = (A(k, k + d) - sum_j L(k + d, j) L(k, j)) / L(k, k), j < k.
                        double sum = band_[4 * k + d];
                        for (std::size_t j = k + d >= 3 ? k + d - 3 : 0; j < k; ++j)
                            sum -= band_[4 * j + (k + d - j)] * band_[4 * j + (k - j)];
                        band_[4 * k + d] = sum / lkk;
                    }
                }
                // Forward (L y = g) and back (L^T dx = y) substitution; step_ = -dx.
                for (std::size_t k = 0; k < free_; ++k)
                {
                    double sum = gradient_[k];
                    for (std::size_t j = k >= 3 ? k - 3 : 0; j < k; ++j)
                        sum -= band_[4 * j + (k - j)] * step_[j];
                    step_[k] = sum / band_[4 * k];
                }
                for (std::size_t k = free_; k-- > 0;)
                {
                    double sum = step_[k];
                    for (std::size_t d = 1; d < 4 && k + d < free_; ++d)
                        sum -= band_[4 * k + d] * step_[k + d];
                    step_[k] = sum / band_[4 * k];
                }
                double decrease = 0.0;
                for (std::size_t k = 0; k < free_; ++k)
                {
                    if (!std::isfinite(step_[k]))
                        return NAN;
                    step_[k] = -step_[k];
                }
                for (std::size_t i = 0; i < segments_; ++i)
                {
                    const double *J = &jacobian_[RESIDUALS * 4 * i];
                    const double *r = &residuals_[RESIDUALS * i];
                    double dz[4];
                    for (int c = 0; c < 4; ++c)
                    {
                        const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(2 * i) - offset_ + c;
                        dz[c] =
                            k < 0 || k >= static_cast<std::ptrdiff_t>(free_) ? 0.0 : step_[static_cast<std::size_t>(k)];
                    }
                    for (int row = 0; row < RESIDUALS; ++row)
                    {
                        const double m = J[4 * row] * dz[0] + J[4 * row + 1] * dz[1] + J[4 * row + 2] * dz[2] +
                                         J[4 * row + 3] * dz[3];
                        decrease -= m * (r[row] + 0.5 * m);
                    }
                }
                if (departure_)
                {
                    const double m = departureJacobian_ * step_[0];
                    decrease -= m * (departureResidual_ + 0.5 * m);
                }
                return decrease;
            }

            /** Cost at P(x + alpha step) (written to candidate_), or infinity when it cannot be evaluated. */
            double trialCost(const std::vector<double> &x, double alpha)
            {
                std::copy(x.begin(), x.end(), candidate_.begin());
                double *c = candidate_.data() + offset_;
                for (std::size_t k = 0; k < free_; ++k)
                    c[k] = std::max(c[k] + alpha * step_[k], lower_[k]);
                double cost = 0.0;
                return evaluate(candidate_.data(), cost, false) ? cost : INFINITY;
            }

            /**
             * Ceres' projected Armijo line search along step_ from alpha = 1, halving; scales step_ by the
             * accepted alpha (unchanged when none is) and leaves the candidate P(x + step_) in candidate_.
             */
            double lineSearch(const std::vector<double> &x, double cost)
            {
                double slope = 0.0, stepMax = 0.0;
                for (std::size_t k = 0; k < free_; ++k)
                {
                    slope += gradient_[k] * step_[k];
                    stepMax = std::max(stepMax, std::abs(step_[k]));
                }
                double alpha = 1.0;
                const double fullCost = trialCost(x, 1.0);
                double value = fullCost;
                for (int tries = 1; !(value <= cost + 1e-4 * slope * alpha); ++tries)
                {
                    const double next = 0.5 * alpha;
                    if (tries >= 20 || next * stepMax < 1e-9)
                    {
                        // No sufficient decrease: Ceres keeps the full (projected) step.
                        if (alpha != 1.0)
                            trialCost(x, 1.0);
                        return fullCost;
                    }
                    alpha = next;
                    value = trialCost(x, alpha);
                }
                if (alpha != 1.0)
                    for (std::size_t k = 0; k < free_; ++k)
                        step_[k] *= alpha;
                return value;
            }

            std::vector<std::unique_ptr<SegmentResidual>> blocks_;
            std::unique_ptr<DepartureWindowResidual> departure_;
            std::size_t segments_;
            std::ptrdiff_t offset_; ///< x index of the first free variable: 2, or 0 when t_0 is free
            std::size_t free_;
            double departureResidual_{0.0}, departureJacobian_{0.0}; ///< the departure row at the current point
            std::vector<double> lower_;
            bool bounded_{false};
            std::vector<double> residuals_, jacobian_, gradient_, columnNorm_, diagonal_, band_, step_, candidate_;
        };

        /** Largest g / scale (unit-free violation; <= 0 when feasible). */
        double normalisedViolation(const std::vector<double> &g, const std::vector<double> &scale)
        {
            double worst = -INFINITY;
            for (std::size_t k = 0; k < g.size(); ++k)
                worst = std::max(worst, g[k] / scale[k]);
            return worst;
        }
    } // namespace

    TimingOptimizer::TimingOptimizer(const TimingOptimizerOptions &options) : options_(options) {}

    ceres::Solver::Options TimingOptimizer::solverOptions(std::size_t nodeCount) const
    {
        ceres::Solver::Options o;
        o.linear_solver_type = static_cast<int>(nodeCount) > options_.denseNodeLimit ? ceres::SPARSE_NORMAL_CHOLESKY
                                                                                     : ceres::DENSE_NORMAL_CHOLESKY;
        o.sparse_linear_algebra_library_type = options_.sparseLibrary;
        o.max_num_iterations = options_.maxInnerIterations;
        o.logging_type = ceres::SILENT;
        o.minimizer_progress_to_stdout = false;
        o.num_threads = 1;
        o.function_tolerance = options_.firstFunctionTolerance;
        o.gradient_tolerance = options_.gradientTolerance;
        o.parameter_tolerance = 1e-12;
        // Levenberg-Marquardt's damping is diag(J^T J) already, which makes the step invariant to column
        // scaling: Jacobi scaling only cost time (same iterates on 11 of 12 benchmark sizes, -8 %).
        o.jacobi_scaling = false;
        // With bounds Ceres line-searches along the projected step; bisection needs no gradients there.
        o.line_search_interpolation_type = ceres::BISECTION;
        return o;
    }

    OptimizationOutcome TimingOptimizer::optimize(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                                  std::vector<double> t, std::vector<double> v) const
    {
        // The subproblems are non-convex: different start penalties can end in different local optima.
        // They are tried in order until one converges; the cheapest accepted point wins.
        OptimizationOutcome best;
        bool first = true;
        for (double rho0 : options_.initialPenalties)
        {
            OptimizationOutcome o = solveAugmentedLagrangian(data, bounds, t, v, rho0);
            const int outer = best.outerIterations + o.outerIterations,
                      inner = best.ceresIterations + o.ceresIterations;
            if (first || o.cost < best.cost)
                best = std::move(o);
            best.outerIterations = outer;
            best.ceresIterations = inner;
            first = false;
            // A run that converged is trusted; the next start penalty is only a rescue.
            if (options_.stopAtFirstConverged && best.converged)
                break;
        }
        return best;
    }

    OptimizationOutcome TimingOptimizer::solveAugmentedLagrangian(const TimingProblemData &data,
                                                                  const NodeTimeBounds &bounds,
                                                                  const std::vector<double> &t,
                                                                  const std::vector<double> &v, double rho0) const
    {
        OptimizationOutcome out;
        const MotionLimits limits = data.limits.shrunk(options_.limitMargin);
        // A search timing that departs after the start time waits there: only then is t_0 a variable
        // (otherwise the problem is exactly the one without a wait).
        TimingProblemBuilder builder(data, bounds, limits, true, t[0] > data.startTime);
        AugmentedLagrangianState al;
        al.rho = rho0;
        std::vector<double> x = interleave(t, v);

        // Either solver is set up once and re-solved from where the previous subproblem ended (the
        // multipliers and rho are read through &al).
        const double speedBoundAbove = options_.speedBoundAbove * limits.maxSpeed;
        std::unique_ptr<ceres::Problem> problem;
        std::unique_ptr<ChainLevenbergMarquardt> chain;
        if (options_.solver == SubproblemSolver::Ceres)
        {
            problem = std::make_unique<ceres::Problem>();
            builder.build(*problem, x, al, speedBoundAbove);
        }
        else
            chain = std::make_unique<ChainLevenbergMarquardt>(
                builder.residuals(al), builder.lowerBounds(x, speedBoundAbove), builder.departureResidual(al));
        ceres::Solver::Options solverOpts = solverOptions(data.nodeCount());

        // A point is accepted when its violation of the shrunk limits is below half the margin: it then
        // satisfies the true limits with room to spare.
        const double acceptViolation = 0.5 * options_.limitMargin;
        std::vector<double> g, scale, ts, vs;
        std::vector<double> bestX = x;
        double bestCost = timingCost(data, t, v);
        double previousViolation = 1e300, previousCost = bestCost;
        for (int outer = 0; outer < options_.maxOuterIterations; ++outer)
        {
            if (chain)
                out.ceresIterations += chain->solve(x, solverOpts.max_num_iterations, solverOpts.function_tolerance,
                                                    solverOpts.gradient_tolerance);
            else
            {
                ceres::Solver::Summary summary;
                ceres::Solve(solverOpts, problem.get(), &summary);
                out.ceresIterations += static_cast<int>(summary.iterations.size());
            }
            out.outerIterations = outer + 1;

            builder.evaluateConstraints(x, g, scale);
            const double violation = normalisedViolation(g, scale);
            for (std::size_t k = 0; k < g.size(); ++k)
                al.lambda[k] = std::max(0.0, al.lambda[k] + al.rho * g[k] / scale[k]);
            split(x, ts, vs);
            const double cost = timingCost(data, ts, vs);
            // Keep the best point that satisfies the (margin-shrunk) constraints.
            if (violation <= acceptViolation && cost <= bestCost)
            {
                bestCost = cost;
                bestX = x;
            }
            // Not at the first subproblem: there previousCost is the start's, which an unmoved point repeats.
            const bool feasible = violation <= options_.feasibilityTolerance;
            if (outer > 0 && feasible && std::abs(cost - previousCost) <= options_.costTolerance * std::max(1.0, cost))
            {
                out.converged = true;
                break;
            }
            if (violation > options_.violationReduction * previousViolation)
                al.rho = std::min(options_.maxPenalty, al.rho * options_.penaltyGrowth);
            previousViolation = std::max(violation, 0.0);
            previousCost = cost;
            // Later subproblems start next to their solution: a few warm iterations suffice (inexact AL).
            // Each is solved as exactly as the multipliers deserve: to the square of this violation.
            solverOpts.max_num_iterations = options_.warmInnerIterations;
            solverOpts.function_tolerance =
                std::clamp(previousViolation * previousViolation, options_.innerFunctionTolerance,
                           options_.firstFunctionTolerance);
        }
        split(bestX, out.t, out.v);
        out.cost = bestCost;
        builder.evaluateConstraints(bestX, g, scale);
        out.maxViolation = normalisedViolation(g, scale);
        return out;
    }
} // namespace lastmile::timing
