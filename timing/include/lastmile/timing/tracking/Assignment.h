#pragma once

#include <vector>

#include <Eigen/Core>

namespace lastmile::timing
{
    /**
     * \brief Optimal assignment (Hungarian / Kuhn-Munkres with potentials, O((n + m)^3)).
     *
     * Rows (tracks) are matched to distinct columns (detections). cost(i, j) = +infinity forbids a
     * pair (e.g. outside the gate). Each row may instead stay unmatched at cost \e unmatchedRowCost
     * (+infinity: every row must be matched); unmatched columns cost nothing. Returns, for each row,
     * its column or -1, minimising sum of matched costs + unmatchedRowCost * (number of unmatched rows).
     * Ties are broken deterministically (same input, same answer).
     *
     * \throws std::invalid_argument for a NaN or -infinity cost or unmatchedRowCost
     * \throws std::runtime_error when unmatchedRowCost is infinite and no finite complete matching exists
     */
    std::vector<int> solveAssignment(const Eigen::MatrixXd &cost, double unmatchedRowCost);

    /** \brief The objective solveAssignment() minimises, for a given row-to-column map (-1 = unmatched). */
    double assignmentCost(const Eigen::MatrixXd &cost, double unmatchedRowCost, const std::vector<int> &rowToColumn);
} // namespace lastmile::timing
