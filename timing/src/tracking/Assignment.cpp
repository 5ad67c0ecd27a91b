#include "lastmile/timing/tracking/Assignment.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lastmile::timing
{
    namespace
    {
        constexpr double INF = std::numeric_limits<double>::infinity();

        /**
         * Square min-cost perfect matching (shortest augmenting paths with row/column potentials).
         * a is (N+1) x (N+1), 1-based; +inf entries are never chosen. Returns p[j] = row of column j.
         */
        std::vector<int> hungarianSquare(const std::vector<std::vector<double>> &a, int N)
        {
            std::vector<double> u(N + 1, 0.0), v(N + 1, 0.0);
            std::vector<int> p(N + 1, 0), way(N + 1, 0);
            for (int i = 1; i <= N; ++i)
            {
                p[0] = i;
                int j0 = 0;
                std::vector<double> minv(N + 1, INF);
                std::vector<char> used(N + 1, 0);
                do
                {
                    used[j0] = 1;
                    const int i0 = p[j0];
                    double delta = INF;
                    int j1 = -1;
                    for (int j = 1; j <= N; ++j)
                    {
                        if (used[j])
                            continue;
                        if (a[i0][j] < INF)
                        {
                            const double cur = a[i0][j] - u[i0] - v[j];
                            if (cur < minv[j])
                            {
                                minv[j] = cur;
                                way[j] = j0;
                            }
                        }
                        if (minv[j] < delta)
                        {
                            delta = minv[j];
                            j1 = j;
                        }
                    }
                    if (j1 < 0)
                        throw std::runtime_error("assignment: no complete matching at finite cost exists");
                    for (int j = 0; j <= N; ++j)
                    {
                        if (used[j])
                        {
                            u[p[j]] += delta;
                            v[j] -= delta;
                        }
                        else
                            minv[j] -= delta;
                    }
                    j0 = j1;
                } while (p[j0] != 0);
                do
                {
                    const int j1 = way[j0];
                    p[j0] = p[j1];
                    j0 = j1;
                } while (j0 != 0);
            }
            return p;
        }

        void checkCosts(const Eigen::MatrixXd &cost, double unmatchedRowCost)
        {
            for (Eigen::Index i = 0; i < cost.rows(); ++i)
                for (Eigen::Index j = 0; j < cost.cols(); ++j)
                    if (std::isnan(cost(i, j)) || cost(i, j) == -INF)
                        throw std::invalid_argument("assignment: cost(" + std::to_string(i) + ", " + std::to_string(j) +
                                                    ") is NaN or -infinity");
            if (std::isnan(unmatchedRowCost) || unmatchedRowCost == -INF)
                throw std::invalid_argument("assignment: the unmatched-row cost is NaN or -infinity");
        }
    } // namespace

    std::vector<int> solveAssignment(const Eigen::MatrixXd &cost, double unmatchedRowCost)
    {
        checkCosts(cost, unmatchedRowCost);
        const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
        std::vector<int> result(static_cast<std::size_t>(n), -1);
        if (n == 0)
            return result;
        // Square padding: columns m..m+n-1 are "row i unmatched" (only row i may take column m+i);
        // rows n..n+m-1 are "column j unmatched" (free on column j, free on every dummy column).
        const int N = n + m;
        std::vector<std::vector<double>> a(N + 1, std::vector<double>(N + 1, INF));
        for (int i = 0; i < n; ++i)
        {
            for (int j = 0; j < m; ++j)
                a[i + 1][j + 1] = cost(i, j);
            a[i + 1][m + i + 1] = unmatchedRowCost;
        }
        for (int r = n; r < N; ++r)
        {
            a[r + 1][r - n + 1] = 0.0;
            for (int j = m; j < N; ++j)
                a[r + 1][j + 1] = 0.0;
        }
        const std::vector<int> p = hungarianSquare(a, N);
        for (int j = 1; j <= m; ++j)
            if (p[j] >= 1 && p[j] <= n)
                result[static_cast<std::size_t>(p[j] - 1)] = j - 1;
        return result;
    }

    double assignmentCost(const Eigen::MatrixXd &cost, double unmatchedRowCost, const std::vector<int> &rowToColumn)
    {
        if (static_cast<Eigen::Index>(rowToColumn.size()) != cost.rows())
            throw std::invalid_argument("assignment cost: one entry per row expected");
        double total = 0.0;
        for (std::size_t i = 0; i < rowToColumn.size(); ++i)
        {
            const int j = rowToColumn[i];
            if (j < 0)
                total += unmatchedRowCost;
            else
            {
                if (j >= cost.cols())
                    throw std::invalid_argument("assignment cost: column index out of range");
                total += cost(static_cast<Eigen::Index>(i), j);
            }
        }
        return total;
    }
} // namespace lastmile::timing
