#include "lastmile/timing/TimingOptimizer.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "lastmile/timing/ChainLevenbergMarquardt.h"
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

        /** The chain solver's blocks: the builder's segment residuals as cost functions. */
        std::vector<std::unique_ptr<ceres::CostFunction>>
        asCostFunctions(std::vector<std::unique_ptr<SegmentResidual>> residuals)
        {
            std::vector<std::unique_ptr<ceres::CostFunction>> blocks;
            blocks.reserve(residuals.size());
            for (auto &r : residuals)
                blocks.push_back(std::move(r));
            return blocks;
        }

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
            chain = std::make_unique<ChainLevenbergMarquardt>(asCostFunctions(builder.residuals(al)),
                                                              builder.lowerBounds(x, speedBoundAbove),
                                                              builder.departureResidual(al));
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
