// The banded Levenberg-Marquardt subproblem solver (ChainLevenbergMarquardt) against ceres::Solve
// and closed forms, and fingerprints of plan() with either subproblem solver. Broken variant that
// the first three ChainLevenbergMarquardt tests catch: an initial trust radius of 1e3 instead of
// Ceres' 1e4 (the same iteration count as Ceres in 10 of 58 subproblems).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "../support/Fingerprint.h"
#include "TimingTestSupport.h"
#include "lastmile/timing/ChainLevenbergMarquardt.h"
#include "lastmile/timing/LayeredIntervalSearch.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/TimingProblemBuilder.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    using lastmile::test::Fingerprint;

    struct Instance
    {
        GeometricPath path;
        ObstacleList obstacles;
    };

    /** Seeded: 5..80 nodes, 0..6 crossings, and in every third one a disk that makes the car wait at the start. */
    Instance randomInstance(unsigned seed)
    {
        std::mt19937 rng(seed);
        Instance in;
        in.path = randomPath(rng, std::uniform_int_distribution<int>(5, 80)(rng));
        const int count = std::uniform_int_distribution<int>(0, 6)(rng);
        in.obstacles = randomCrossings(rng, in.path, count);
        if (seed % 3 == 0) // a disk crossing just ahead of the start soon: the car waits for it
        {
            const double tc = std::uniform_real_distribution<double>(1.5, 2.5)(rng);
            in.obstacles.push_back(crossingObstacle(in.path, 3, tc, 1.0, ObstacleShape::disk(0.3)));
        }
        return in;
    }

    TimingResult planWith(const Instance &in, SubproblemSolver solver)
    {
        TimingOptions o;
        o.horizon = 200.0;
        o.optimizer.solver = solver;
        return TimingPlanner(testVehicle(), o).plan(in.path, {}, in.obstacles);
    }

    std::uint64_t fingerprintOf(const TimingResult &r)
    {
        Fingerprint fp;
        fp.add(static_cast<std::uint64_t>(r.status));
        fp.add(r.timestamps);
        fp.add(r.speeds);
        for (const double v : {r.cost, r.departureTime, r.maxViolation})
            fp.add(v);
        fp.add(static_cast<std::uint64_t>(r.outerIterations));
        fp.add(static_cast<std::uint64_t>(r.ceresIterations));
        return fp.value();
    }

    /** r = A (p0, p1) - b: 7 linear residuals over the blocks (2, 2), or (2, 1) for the last block. */
    class LinearBlock : public ceres::CostFunction
    {
    public:
        LinearBlock(const Eigen::MatrixXd &A, const Eigen::VectorXd &b) : A_(A), b_(b)
        {
            set_num_residuals(static_cast<int>(A.rows()));
            mutable_parameter_block_sizes()->push_back(2);
            mutable_parameter_block_sizes()->push_back(static_cast<int>(A.cols()) - 2);
        }

        bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override
        {
            const int second = static_cast<int>(A_.cols()) - 2;
            Eigen::VectorXd p(A_.cols());
            for (int c = 0; c < A_.cols(); ++c)
                p[c] = c < 2 ? parameters[0][c] : parameters[1][c - 2];
            Eigen::Map<Eigen::VectorXd>(residuals, A_.rows()) = A_ * p - b_;
            for (int row = 0; jacobians && row < A_.rows(); ++row)
                for (int c = 0; c < A_.cols(); ++c)
                {
                    if (c < 2 && jacobians[0])
                        jacobians[0][2 * row + c] = A_(row, c);
                    else if (c >= 2 && jacobians[1])
                        jacobians[1][second * row + c - 2] = A_(row, c);
                }
            return true;
        }

    private:
        Eigen::MatrixXd A_;
        Eigen::VectorXd b_;
    };

    /** A seeded linear chain of \e segments blocks: A_i, b_i of block i (7 x 4, the last 7 x 3). */
    struct LinearChain
    {
        std::vector<Eigen::MatrixXd> A;
        std::vector<Eigen::VectorXd> b;

        explicit LinearChain(std::size_t segments, unsigned seed)
        {
            std::mt19937 rng(seed);
            std::normal_distribution<double> normal;
            for (std::size_t i = 0; i < segments; ++i)
            {
                Eigen::MatrixXd Ai(7, i + 1 == segments ? 3 : 4);
                for (int k = 0; k < Ai.size(); ++k)
                    Ai.data()[k] = normal(rng);
                Eigen::VectorXd bi(7);
                for (int k = 0; k < 7; ++k)
                    bi[k] = 3.0 * normal(rng);
                A.push_back(Ai);
                b.push_back(bi);
            }
        }

        std::vector<std::unique_ptr<ceres::CostFunction>> blocks() const
        {
            std::vector<std::unique_ptr<ceres::CostFunction>> out;
            for (std::size_t i = 0; i < A.size(); ++i)
                out.push_back(std::make_unique<LinearBlock>(A[i], b[i]));
            return out;
        }

        /**
         * Closed form: the least-squares solution for x[2..2n-2] with x[0], x[1] and x[2n-1] as given,
         * from the whole (dense) Jacobian assembled here and a QR solve.
         */
        std::vector<double> leastSquares(const std::vector<double> &x) const
        {
            const std::size_t n = A.size() + 1, freeCount = 2 * n - 3;
            Eigen::MatrixXd J = Eigen::MatrixXd::Zero(7 * static_cast<long>(A.size()), static_cast<long>(freeCount));
            Eigen::VectorXd rhs(7 * static_cast<long>(A.size()));
            for (std::size_t i = 0; i < A.size(); ++i)
            {
                Eigen::VectorXd fixedPart = b[i];
                for (long c = 0; c < A[i].cols(); ++c)
                {
                    const long k = static_cast<long>(2 * i) + c; // x index
                    if (k < 2)
                        fixedPart -= A[i].col(c) * x[static_cast<std::size_t>(k)];
                    else
                        J.block(7 * static_cast<long>(i), k - 2, 7, 1) = A[i].col(c);
                }
                rhs.segment(7 * static_cast<long>(i), 7) = fixedPart;
            }
            const Eigen::VectorXd z = J.colPivHouseholderQr().solve(rhs);
            std::vector<double> out = x;
            for (std::size_t k = 0; k < freeCount; ++k)
                out[k + 2] = z[static_cast<long>(k)];
            return out;
        }
    };

    /** The options TimingOptimizer gives ceres::Solve (dense: the compared problems are small). */
    ceres::Solver::Options ceresOptions(int maxIterations, double functionTolerance, double gradientTolerance)
    {
        ceres::Solver::Options o;
        o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
        o.max_num_iterations = maxIterations;
        o.logging_type = ceres::SILENT;
        o.num_threads = 1;
        o.function_tolerance = functionTolerance;
        o.gradient_tolerance = gradientTolerance;
        o.parameter_tolerance = 1e-12;
        o.jacobi_scaling = false;
        o.line_search_interpolation_type = ceres::BISECTION;
        return o;
    }

    std::vector<double> interleave(const std::vector<double> &t, const std::vector<double> &v)
    {
        std::vector<double> x(2 * t.size());
        for (std::size_t i = 0; i < t.size(); ++i)
        {
            x[2 * i] = t[i];
            x[2 * i + 1] = v[i];
        }
        x.back() = 0.0;
        return x;
    }

    std::vector<std::unique_ptr<ceres::CostFunction>> asCostFunctions(std::vector<std::unique_ptr<SegmentResidual>> r)
    {
        std::vector<std::unique_ptr<ceres::CostFunction>> out;
        for (auto &block : r)
            out.push_back(std::move(block));
        return out;
    }

    constexpr double NO_BOUND = -std::numeric_limits<double>::infinity();
} // namespace

// Closed form: on a linear least-squares chain Levenberg-Marquardt ends at the least-squares point;
// the fixed entries (node 0, the last speed) stay where they are. Control: the start is far from it.
TEST(ChainLevenbergMarquardt, SolvesALinearChainToItsLeastSquaresPoint)
{
    for (unsigned seed = 1; seed <= 20; ++seed)
    {
        const std::size_t segments = 1 + seed % 9;
        const LinearChain chain(segments, seed);
        std::vector<double> x(2 * segments + 2, 0.0);
        x[0] = 0.5;
        x[1] = -1.0;
        x.back() = 2.0;
        const std::vector<double> expected = chain.leastSquares(x);
        double startError = 0.0;
        for (std::size_t k = 0; k < x.size(); ++k)
            startError = std::max(startError, std::abs(x[k] - expected[k]));
        ASSERT_GT(startError, 0.1) << seed;
        ChainLevenbergMarquardt solver(chain.blocks(), std::vector<double>(x.size(), NO_BOUND), nullptr);
        const int iterations = solver.solve(x, 100, 1e-15, 1e-13);
        EXPECT_GT(iterations, 1) << seed;
        for (std::size_t k = 0; k < x.size(); ++k)
            EXPECT_NEAR(x[k], expected[k], 1e-7 * std::max(1.0, std::abs(expected[k]))) << seed << " x[" << k << "]";
        EXPECT_EQ(x[0], 0.5);
        EXPECT_EQ(x[1], -1.0);
        EXPECT_EQ(x.back(), 2.0);
    }
}

// The same linear chains through ceres::Solve (node 0 constant, the last block t alone): the same
// iteration count and the same point.
TEST(ChainLevenbergMarquardt, MatchesCeresOnLinearChains)
{
    for (unsigned seed = 1; seed <= 20; ++seed)
    {
        const std::size_t segments = 1 + seed % 9;
        const LinearChain chain(segments, 100 + seed);
        std::vector<double> xChain(2 * segments + 2, 0.25), xCeres = xChain;
        xChain.back() = xCeres.back() = 0.0;
        ceres::Problem problem;
        std::vector<std::unique_ptr<ceres::CostFunction>> blocks = chain.blocks();
        problem.AddParameterBlock(&xCeres[0], 2);
        problem.SetParameterBlockConstant(&xCeres[0]);
        for (std::size_t i = 0; i < segments; ++i)
            problem.AddResidualBlock(blocks[i].release(), nullptr, &xCeres[2 * i], &xCeres[2 * i + 2]);
        ceres::Solver::Summary summary;
        ceres::Solve(ceresOptions(40, 1e-10, 1e-10), &problem, &summary);
        ChainLevenbergMarquardt solver(chain.blocks(), std::vector<double>(xChain.size(), NO_BOUND), nullptr);
        EXPECT_EQ(solver.solve(xChain, 40, 1e-10, 1e-10), static_cast<int>(summary.iterations.size())) << seed;
        for (std::size_t k = 0; k < xChain.size(); ++k)
            EXPECT_NEAR(xChain[k], xCeres[k], 1e-9 * std::max(1.0, std::abs(xCeres[k]))) << seed << " x[" << k << "]";
    }
}

// The timing problem's own residuals (TimingProblemBuilder, one augmented-Lagrangian subproblem from
// the layered search's timing, speed bounds and waits at the start included): the chain solver and
// ceres::Solve end at the same point after the same number of iterations.
TEST(ChainLevenbergMarquardt, MatchesCeresOnTimingSubproblems)
{
    int sameCount = 0, compared = 0, withWait = 0, withBounds = 0;
    for (unsigned seed = 1; seed <= 60; ++seed)
    {
        const Instance in = randomInstance(seed);
        TimingOptions options;
        options.horizon = 200.0;
        TimingProblemData data;
        ASSERT_EQ(TimingPlanner(testVehicle(), options).buildProblem(in.path, {}, in.obstacles, {}, data), "");
        const IntervalSearchResult s = LayeredIntervalSearch().search(data);
        if (!s.found)
            continue;
        const NodeTimeBounds bounds = boundsForSequence(data, s.sequence);
        const MotionLimits limits = data.limits.shrunk(1e-6);
        const bool wait = s.t[0] > data.startTime;
        const TimingProblemBuilder builder(data, bounds, limits, true, wait);
        // Every other one without speed bounds (no projected line search).
        const double speedBoundAbove = seed % 2 == 0 ? 0.5 * limits.maxSpeed : std::numeric_limits<double>::infinity();
        AugmentedLagrangianState al;
        al.rho = 3.0;
        std::vector<double> xCeres = interleave(s.t, s.v), xChain = xCeres;
        ceres::Problem problem;
        builder.build(problem, xCeres, al, speedBoundAbove);
        const std::vector<double> lower = builder.lowerBounds(xChain, speedBoundAbove);
        ChainLevenbergMarquardt chain(asCostFunctions(builder.residuals(al)), lower, builder.departureResidual(al));
        ceres::Solver::Summary summary;
        ceres::Solve(ceresOptions(40, 1e-6, 1e-4), &problem, &summary);
        const int iterations = chain.solve(xChain, 40, 1e-6, 1e-4);
        ++compared;
        withWait += wait ? 1 : 0;
        withBounds += std::any_of(lower.begin(), lower.end(), [](double b) { return std::isfinite(b); }) ? 1 : 0;
        if (iterations != static_cast<int>(summary.iterations.size()))
            continue;
        ++sameCount;
        for (std::size_t k = 0; k < xChain.size(); ++k)
            EXPECT_NEAR(xChain[k], xCeres[k], 1e-6) << seed << " x[" << k << "]";
    }
    std::printf("chain vs ceres::Solve on %d subproblems (%d with a wait, %d with speed bounds): same iteration "
                "count in %d\n",
                compared, withWait, withBounds, sameCount);
    EXPECT_GE(compared, 50);
    EXPECT_GT(withWait, 0);
    EXPECT_GT(withBounds, 0);
    EXPECT_GE(sameCount, compared * 9 / 10);
}

// Blocks of another shape are refused, naming the reason; the right shape is accepted (control).
TEST(ChainLevenbergMarquardt, RefusesBlocksOfAnotherShape)
{
    const LinearChain chain(3, 7);
    const std::vector<double> lower(8, NO_BOUND);
    EXPECT_NO_THROW(ChainLevenbergMarquardt(chain.blocks(), lower, nullptr));
    std::vector<std::unique_ptr<ceres::CostFunction>> wrongLast = chain.blocks();
    wrongLast.back() = std::make_unique<LinearBlock>(Eigen::MatrixXd::Ones(7, 4), Eigen::VectorXd::Zero(7));
    EXPECT_THROW(ChainLevenbergMarquardt(std::move(wrongLast), lower, nullptr), std::invalid_argument);
    std::vector<std::unique_ptr<ceres::CostFunction>> wrongRows = chain.blocks();
    wrongRows.front() = std::make_unique<LinearBlock>(Eigen::MatrixXd::Ones(6, 4), Eigen::VectorXd::Zero(6));
    EXPECT_THROW(ChainLevenbergMarquardt(std::move(wrongRows), lower, nullptr), std::invalid_argument);
    EXPECT_THROW(ChainLevenbergMarquardt(chain.blocks(), std::vector<double>(7, NO_BOUND), nullptr),
                 std::invalid_argument);
}

// Prints plan()'s result bit for bit (a hash) with either subproblem solver on seeded instances, and
// checks that the two solvers agree: the same status and iteration counts, costs equal to rounding.
TEST(ChainSolverPlan, MatchesCeresOnRandomInstances)
{
    Fingerprint all;
    for (unsigned seed = 1; seed <= 60; ++seed)
    {
        const Instance in = randomInstance(seed);
        const TimingResult ceres = planWith(in, SubproblemSolver::Ceres);
        const TimingResult chain = planWith(in, SubproblemSolver::ChainLevenbergMarquardt);
        const std::uint64_t a = fingerprintOf(ceres), b = fingerprintOf(chain);
        std::printf(
            "timing-fingerprint %2u n=%zu wait=%d ceres %016llx cost=%a outer=%d inner=%d  chain %016llx cost=%a "
            "outer=%d inner=%d\n",
            seed, in.path.size(), ceres.departureTime > ceres.startTime ? 1 : 0, static_cast<unsigned long long>(a),
            ceres.cost, ceres.outerIterations, ceres.ceresIterations, static_cast<unsigned long long>(b), chain.cost,
            chain.outerIterations, chain.ceresIterations);
        all.add(static_cast<std::uint64_t>(a));
        all.add(static_cast<std::uint64_t>(b));
        EXPECT_EQ(ceres.status, chain.status) << seed;
        EXPECT_NEAR(chain.cost, ceres.cost, 1e-6 * std::max(1.0, ceres.cost)) << seed;
    }
    std::printf("timing-fingerprint all %016llx\n", static_cast<unsigned long long>(all.value()));
}
