#include "lastmile/timing/TimingOptimizer.h"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>

#include "lastmile/timing/TimingProblemBuilder.h"

namespace lastmile::timing
{
    TimingOptimizer::TimingOptimizer(const TimingOptimizerOptions &options) : options_(options) {}

    OptimizationOutcome TimingOptimizer::optimize(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                                  std::vector<double> t, std::vector<double> v) const
    {
        // The subproblems are non-convex: different initial penalties end in different local optima,
        // so every configured start penalty is tried and the cheapest accepted point wins.
        OptimizationOutcome best;
        bool first = true;
        for (double rho0 : options_.initialPenalties)
        {
            OptimizationOutcome o = solveOnce(data, bounds, t, v, rho0);
            const int outer = best.outerIterations + o.outerIterations,
                      inner = best.ceresIterations + o.ceresIterations;
            if (first || o.cost < best.cost)
                best = std::move(o);
            best.outerIterations = outer;
            best.ceresIterations = inner;
            first = false;
        }
        return best;
    }

    OptimizationOutcome TimingOptimizer::solveOnce(const TimingProblemData &data, const NodeTimeBounds &bounds,
                                                   std::vector<double> t, std::vector<double> v, double rho0) const
    {
        OptimizationOutcome out;
        const MotionLimits limits = data.limits.shrunk(options_.limitMargin);
        TimingProblemBuilder builder(data, bounds, limits);
        AugmentedLagrangianState al;
        al.rho = rho0;

        ceres::Problem::Options problemOptions;
        problemOptions.enable_fast_removal = false;
        ceres::Problem problem(problemOptions);
        builder.build(problem, t, v, al);

        ceres::Solver::Options solverOptions;
        solverOptions.linear_solver_type =
            data.nodeCount() > 24 ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_NORMAL_CHOLESKY;
        solverOptions.max_num_iterations = options_.maxInnerIterations;
        solverOptions.logging_type = ceres::SILENT;
        solverOptions.minimizer_progress_to_stdout = false;
        solverOptions.num_threads = 1;
        solverOptions.function_tolerance = 1e-12;
        solverOptions.gradient_tolerance = 1e-12;
        solverOptions.parameter_tolerance = 1e-12;

        // A point is accepted when its violation of the shrunk limits is below half the margin: it then
        // satisfies the true limits with room to spare.
        const double acceptViolation = 0.5 * options_.limitMargin;
        std::vector<double> g;
        std::vector<double> bestT = t, bestV = v;
        double bestCost = timingCost(data, t, v);
        double previousViolation = 1e300, previousCost = bestCost;
        for (int outer = 0; outer < options_.maxOuterIterations; ++outer)
        {
            ceres::Solver::Summary summary;
            ceres::Solve(solverOptions, &problem, &summary);
            out.ceresIterations += static_cast<int>(summary.iterations.size());
            out.outerIterations = outer + 1;

            builder.evaluateConstraints(t, v, g);
            double violation = -1e300;
            for (std::size_t k = 0; k < g.size(); ++k)
            {
                violation = std::max(violation, g[k]);
                al.lambda[k] = std::max(0.0, al.lambda[k] + al.rho * g[k]);
            }
            const double cost = timingCost(data, t, v);
            // Keep the best point that satisfies the (margin-shrunk) constraints.
            if (violation <= acceptViolation && cost <= bestCost)
            {
                bestCost = cost;
                bestT = t;
                bestV = v;
            }
            const bool feasible = violation <= options_.feasibilityTolerance;
            if (feasible && std::abs(cost - previousCost) <= options_.costTolerance * std::max(1.0, cost))
            {
                out.converged = true;
                break;
            }
            if (violation > 0.25 * previousViolation)
                al.rho = std::min(options_.maxPenalty, al.rho * options_.penaltyGrowth);
            previousViolation = std::max(violation, 0.0);
            previousCost = cost;
        }
        builder.evaluateConstraints(t, v, g);
        double violation = -1e300;
        for (double gk : g)
            violation = std::max(violation, gk);
        if (violation <= acceptViolation && timingCost(data, t, v) <= bestCost)
        {
            bestT = t;
            bestV = v;
            bestCost = timingCost(data, t, v);
        }
        out.t = bestT;
        out.v = bestV;
        out.cost = bestCost;
        builder.evaluateConstraints(bestT, bestV, g);
        out.maxViolation = *std::max_element(g.begin(), g.end());
        return out;
    }
} // namespace lastmile::timing
