#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "lastmile/timing/tracking/Assignment.h"
#include "lastmile/timing/tracking/RandomDraws.h"

using namespace lastmile::timing;

namespace
{
    constexpr double INF = std::numeric_limits<double>::infinity();

    /** Brute force: every partial injective row -> column map (rows may stay unmatched). */
    double bruteForce(const Eigen::MatrixXd &cost, double miss)
    {
        const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
        std::vector<char> used(static_cast<std::size_t>(m), 0);
        double best = INF;
        std::function<void(int, double)> rec = [&](int i, double acc)
        {
            if (i == n)
            {
                best = std::min(best, acc);
                return;
            }
            rec(i + 1, acc + miss);
            for (int j = 0; j < m; ++j)
                if (!used[static_cast<std::size_t>(j)] && cost(i, j) < INF)
                {
                    used[static_cast<std::size_t>(j)] = 1;
                    rec(i + 1, acc + cost(i, j));
                    used[static_cast<std::size_t>(j)] = 0;
                }
        };
        rec(0, 0.0);
        return best;
    }

    void expectValid(const Eigen::MatrixXd &cost, const std::vector<int> &a)
    {
        ASSERT_EQ(static_cast<Eigen::Index>(a.size()), cost.rows());
        std::vector<char> used(static_cast<std::size_t>(cost.cols()), 0);
        for (std::size_t i = 0; i < a.size(); ++i)
        {
            if (a[i] < 0)
                continue;
            ASSERT_LT(a[i], cost.cols());
            ASSERT_FALSE(used[static_cast<std::size_t>(a[i])]) << "column used twice";
            used[static_cast<std::size_t>(a[i])] = 1;
            ASSERT_LT(cost(static_cast<Eigen::Index>(i), a[i]), INF) << "forbidden pair chosen";
        }
    }
} // namespace

// Random small matrices (up to 6 x 6) with forbidden pairs and finite or infinite miss costs.
TEST(Assignment, MatchesBruteForceOnRandomSmallMatrices)
{
    std::mt19937_64 rng(2024);
    for (int trial = 0; trial < 3000; ++trial)
    {
        const int n = static_cast<int>(uniformIndex(rng, 7)), m = static_cast<int>(uniformIndex(rng, 7));
        const double forbidden = 0.5 * uniform01(rng);
        Eigen::MatrixXd cost(n, m);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < m; ++j)
                // Integers make ties common, which exercises tie handling; some negative costs.
                cost(i, j) = uniform01(rng) < forbidden ? INF : std::floor(20.0 * uniform01(rng)) - 3.0;
        const double miss = trial % 3 == 0 ? INF : 15.0 * uniform01(rng);
        const double best = bruteForce(cost, miss);
        SCOPED_TRACE("trial " + std::to_string(trial));
        if (best == INF)
        {
            EXPECT_THROW(solveAssignment(cost, miss), std::runtime_error);
            continue;
        }
        const std::vector<int> a = solveAssignment(cost, miss);
        expectValid(cost, a);
        EXPECT_NEAR(assignmentCost(cost, miss, a), best, 1e-9);
        EXPECT_EQ(a, solveAssignment(cost, miss)); // deterministic
    }
}

// Complete rectangular assignment (every row matched, n <= m) against all permutations.
TEST(Assignment, CompleteRectangularAssignmentIsOptimal)
{
    std::mt19937_64 rng(99);
    for (int trial = 0; trial < 500; ++trial)
    {
        const int n = 1 + static_cast<int>(uniformIndex(rng, 5));
        const int m = n + static_cast<int>(uniformIndex(rng, 3));
        Eigen::MatrixXd cost(n, m);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < m; ++j)
                cost(i, j) = 100.0 * uniform01(rng);
        const std::vector<int> a = solveAssignment(cost, INF);
        expectValid(cost, a);
        for (int j : a)
            EXPECT_GE(j, 0);
        EXPECT_NEAR(assignmentCost(cost, INF, a), bruteForce(cost, INF), 1e-9);
    }
}

TEST(Assignment, EdgeCasesAndBadInput)
{
    EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 3), 1.0).empty());
    EXPECT_EQ(solveAssignment(Eigen::MatrixXd(2, 0), 1.0), (std::vector<int>{-1, -1}));
    EXPECT_THROW(solveAssignment(Eigen::MatrixXd(2, 0), INF), std::runtime_error);
    Eigen::MatrixXd c(2, 2);
    c << 1.0, 2.0, 3.0, NAN;
    EXPECT_THROW(solveAssignment(c, 1.0), std::invalid_argument);
    c(1, 1) = -INF;
    EXPECT_THROW(solveAssignment(c, 1.0), std::invalid_argument);
    c(1, 1) = 4.0;
    EXPECT_THROW(solveAssignment(c, NAN), std::invalid_argument);
    // A pair costlier than leaving its row unmatched is not taken.
    Eigen::MatrixXd one(1, 1);
    one << 5.0;
    EXPECT_EQ(solveAssignment(one, 4.0), (std::vector<int>{-1}));
    EXPECT_EQ(solveAssignment(one, 6.0), (std::vector<int>{0}));
    // The greedy choice (row 0 takes its cheapest column) is not optimal here.
    Eigen::MatrixXd g(2, 2);
    g << 1.0, 2.0, 1.5, 100.0;
    EXPECT_EQ(solveAssignment(g, INF), (std::vector<int>{1, 0}));
}
