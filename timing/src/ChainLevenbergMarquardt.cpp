#include "lastmile/timing/ChainLevenbergMarquardt.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lastmile::timing
{
    namespace
    {
        // Ceres 2.1's defaults (Solver::Options, TrustRegionStrategy::Options, LineSearch), as the optimiser sets them.
        constexpr double INITIAL_RADIUS = 1e4;
        constexpr double MAX_RADIUS = 1e16;
        constexpr double MIN_RADIUS = 1e-32;
        constexpr double MIN_DIAGONAL = 1e-6;
        constexpr double MAX_DIAGONAL = 1e32;
        constexpr double MIN_RELATIVE_DECREASE = 1e-3; ///< a step is accepted above this decrease ratio
        constexpr int MAX_INVALID_STEPS = 5;
        constexpr double PARAMETER_TOLERANCE = 1e-12;
        constexpr double SUFFICIENT_DECREASE = 1e-4; ///< Armijo
        constexpr int MAX_LINE_SEARCH_TRIES = 20;
        constexpr double MIN_LINE_SEARCH_STEP = 1e-9; ///< |alpha step|_inf below which the search gives up
        constexpr std::size_t HALF_BANDWIDTH = 3;

        void requireShape(bool ok, const std::string &what)
        {
            if (!ok)
                throw std::invalid_argument("ChainLevenbergMarquardt: " + what);
        }

        /** \e blocks after checking the shapes of the chain (see the constructor). */
        std::vector<std::unique_ptr<ceres::CostFunction>>
        checkedChain(std::vector<std::unique_ptr<ceres::CostFunction>> blocks, std::size_t lowerSize,
                     const ceres::CostFunction *departure)
        {
            requireShape(!blocks.empty(), "the chain needs at least one block");
            for (std::size_t i = 0; i < blocks.size(); ++i)
            {
                const bool last = i + 1 == blocks.size();
                const std::vector<int32_t> expected{2, last ? 1 : 2};
                requireShape(blocks[i] && blocks[i]->num_residuals() == ChainLevenbergMarquardt::RESIDUALS &&
                                 blocks[i]->parameter_block_sizes() == expected,
                             "block " + std::to_string(i) +
                                 " must have 7 residuals over parameter blocks of sizes 2 and " +
                                 std::to_string(expected[1]));
            }
            requireShape(!departure || (departure->num_residuals() == 1 &&
                                        departure->parameter_block_sizes() == std::vector<int32_t>{2}),
                         "the departure residual must have 1 residual over one parameter block of size 2");
            requireShape(lowerSize == 2 * blocks.size() + 2, "lower must have one bound per x entry (2n)");
            return blocks;
        }
    } // namespace

    ChainLevenbergMarquardt::ChainLevenbergMarquardt(std::vector<std::unique_ptr<ceres::CostFunction>> blocks,
                                                     std::vector<double> lower,
                                                     std::unique_ptr<ceres::CostFunction> departure)
        : blocks_(checkedChain(std::move(blocks), lower.size(), departure.get())), departure_(std::move(departure)),
          segments_(blocks_.size()), offset_(departure_ ? 0 : 2), free_(2 * segments_ + 1 - offset_),
          lower_(lower.begin() + offset_, lower.begin() + offset_ + free_), residuals_(RESIDUALS * segments_),
          jacobian_(RESIDUALS * 4 * segments_), gradient_(free_), columnNorm_(free_), diagonal_(free_),
          band_(4 * free_), step_(free_), candidate_(2 * segments_ + 2)
    {
        bounded_ = std::any_of(lower_.begin(), lower_.end(), [](double b) { return std::isfinite(b); });
    }

    int ChainLevenbergMarquardt::solve(std::vector<double> &x, int maxIterations, double functionTolerance,
                                       double gradientTolerance)
    {
        double *z = x.data() + offset_; // the free variables
        project(z);
        double cost = 0.0;
        if (!evaluate(x.data(), cost, true))
            return 0;
        TrustRegion region{INITIAL_RADIUS, 2.0, false};
        bool successful = true;
        int iteration = 0, invalidSteps = 0;
        double zNorm = bounded_ ? norm(z) : -1.0; // Ceres sets it at iteration 0 only with bounds
        // Ceres' checks after each finished iteration (it is then counted).
        while (iteration < maxIterations && !(successful && projectedGradientNorm(z) <= gradientTolerance) &&
               !(region.radius <= MIN_RADIUS))
        {
            ++iteration;
            const StepResult result = iterate(x, cost, zNorm, region, functionTolerance, invalidSteps);
            if (result == StepResult::Stop)
                return iteration; // Ceres stops here without counting the iteration's step
            successful = result == StepResult::Accepted;
        }
        return iteration + 1;
    }

    inline ChainLevenbergMarquardt::StepResult ChainLevenbergMarquardt::iterate(std::vector<double> &x, double &cost,
                                                                                double &zNorm, TrustRegion &region,
                                                                                double functionTolerance,
                                                                                int &invalidSteps)
    {
        double *z = x.data() + offset_;
        if (!region.reuseDiagonal)
            for (std::size_t k = 0; k < free_; ++k)
                diagonal_[k] = std::clamp(columnNorm_[k], MIN_DIAGONAL, MAX_DIAGONAL);
        region.reuseDiagonal = true;
        const double modelDecrease = computeStep(region.radius);
        if (!(modelDecrease > 0.0))
        {
            if (++invalidSteps >= MAX_INVALID_STEPS)
                return StepResult::Stop;
            region.radius /= region.decreaseFactor;
            region.decreaseFactor *= 2.0;
            return StepResult::Rejected;
        }
        invalidSteps = 0;
        const double candidateCost = bounded_ ? lineSearch(x, cost) : trialCost(x, 1.0);
        if (distance(z, candidate_.data() + offset_) <= PARAMETER_TOLERANCE * (zNorm + PARAMETER_TOLERANCE) ||
            std::abs(cost - candidateCost) <= functionTolerance * cost)
            return StepResult::Stop;
        const double quality = candidateCost == INFINITY ? -INFINITY : (cost - candidateCost) / modelDecrease;
        if (!(quality > MIN_RELATIVE_DECREASE))
        {
            region.radius /= region.decreaseFactor;
            region.decreaseFactor *= 2.0;
            return StepResult::Rejected;
        }
        std::copy(candidate_.begin() + offset_, candidate_.begin() + offset_ + free_, z);
        zNorm = norm(z);
        if (!evaluate(x.data(), cost, true))
            return StepResult::Stop;
        region.radius =
            std::min(MAX_RADIUS, region.radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
        region.decreaseFactor = 2.0;
        region.reuseDiagonal = false;
        return StepResult::Accepted;
    }

    inline void ChainLevenbergMarquardt::project(double *z) const
    {
        if (bounded_)
            for (std::size_t k = 0; k < free_; ++k)
                z[k] = std::max(z[k], lower_[k]);
    }

    inline double ChainLevenbergMarquardt::norm(const double *z) const
    {
        double sum = 0.0;
        for (std::size_t k = 0; k < free_; ++k)
            sum += z[k] * z[k];
        return std::sqrt(sum);
    }

    inline double ChainLevenbergMarquardt::distance(const double *a, const double *b) const
    {
        double sum = 0.0;
        for (std::size_t k = 0; k < free_; ++k)
            sum += (a[k] - b[k]) * (a[k] - b[k]);
        return std::sqrt(sum);
    }

    inline double ChainLevenbergMarquardt::projectedGradientNorm(const double *z) const
    {
        double worst = 0.0;
        for (std::size_t k = 0; k < free_; ++k)
            worst = std::max(worst, std::abs(z[k] - std::max(z[k] - gradient_[k], lower_[k])));
        return worst;
    }

    inline std::ptrdiff_t ChainLevenbergMarquardt::freeIndex(std::size_t block, int column) const
    {
        const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(2 * block) - offset_ + column;
        return k < 0 || k >= static_cast<std::ptrdiff_t>(free_) ? -1 : k;
    }

    inline bool ChainLevenbergMarquardt::evaluate(const double *x, double &cost, bool jacobian)
    {
        cost = 0.0;
        if (jacobian)
        {
            std::fill(gradient_.begin(), gradient_.end(), 0.0);
            std::fill(columnNorm_.begin(), columnNorm_.end(), 0.0);
        }
        for (std::size_t i = 0; i < segments_; ++i)
            if (!evaluateBlock(i, x, cost, jacobian))
                return false;
        if (departure_)
            evaluateDeparture(x, cost, jacobian);
        return std::isfinite(cost);
    }

    inline bool ChainLevenbergMarquardt::evaluateBlock(std::size_t i, const double *x, double &cost, bool jacobian)
    {
        double local[RESIDUALS], jStart[2 * RESIDUALS], jEnd[2 * RESIDUALS];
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
            return true;
        // Columns of x[2i..2i+3]; the first two are fixed for i = 0 (t_0 is free when the car waits),
        // the last one for the last block.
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
            const std::ptrdiff_t k = freeIndex(i, c);
            if (k < 0)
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
        return true;
    }

    inline void ChainLevenbergMarquardt::evaluateDeparture(const double *x, double &cost, bool jacobian)
    {
        const double *parameters[1] = {x};
        double jRow[2], r = 0.0;
        double *jacobians[1] = {jRow};
        departure_->Evaluate(parameters, &r, jacobian ? jacobians : nullptr);
        cost += 0.5 * r * r;
        if (!jacobian)
            return;
        departureResidual_ = r;
        departureJacobian_ = jRow[0];
        gradient_[0] += jRow[0] * r;
        columnNorm_[0] += jRow[0] * jRow[0];
    }

    double ChainLevenbergMarquardt::computeStep(double radius)
    {
        assembleNormalEquations(radius);
        if (!factorBand() || !substitute())
            return NAN;
        return modelDecrease();
    }

    inline void ChainLevenbergMarquardt::assembleNormalEquations(double radius)
    {
        std::fill(band_.begin(), band_.end(), 0.0);
        for (std::size_t i = 0; i < segments_; ++i)
        {
            const double *J = &jacobian_[RESIDUALS * 4 * i];
            for (int a = 0; a < 4; ++a)
            {
                const std::ptrdiff_t ka = freeIndex(i, a);
                if (ka < 0)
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
    }

    inline bool ChainLevenbergMarquardt::factorBand()
    {
        for (std::size_t k = 0; k < free_; ++k)
        {
            double pivot = band_[4 * k];
            for (std::size_t j = k >= HALF_BANDWIDTH ? k - HALF_BANDWIDTH : 0; j < k; ++j)
                pivot -= band_[4 * j + (k - j)] * band_[4 * j + (k - j)];
            if (!(pivot > 0.0) || !std::isfinite(pivot))
                return false;
            const double lkk = std::sqrt(pivot);
            band_[4 * k] = lkk;
            for (std::size_t d = 1; d <= HALF_BANDWIDTH && k + d < free_; ++d)
            {
                // L(k + d, k) = (A(k, k + d) - sum_j L(k + d, j) L(k, j)) / L(k, k), j < k.
                double sum = band_[4 * k + d];
                for (std::size_t j = k + d >= HALF_BANDWIDTH ? k + d - HALF_BANDWIDTH : 0; j < k; ++j)
                    sum -= band_[4 * j + (k + d - j)] * band_[4 * j + (k - j)];
                band_[4 * k + d] = sum / lkk;
            }
        }
        return true;
    }

    inline bool ChainLevenbergMarquardt::substitute()
    {
        // Forward (L y = g) and back (L^T dx = y) substitution; step_ = -dx.
        for (std::size_t k = 0; k < free_; ++k)
        {
            double sum = gradient_[k];
            for (std::size_t j = k >= HALF_BANDWIDTH ? k - HALF_BANDWIDTH : 0; j < k; ++j)
                sum -= band_[4 * j + (k - j)] * step_[j];
            step_[k] = sum / band_[4 * k];
        }
        for (std::size_t k = free_; k-- > 0;)
        {
            double sum = step_[k];
            for (std::size_t d = 1; d <= HALF_BANDWIDTH && k + d < free_; ++d)
                sum -= band_[4 * k + d] * step_[k + d];
            step_[k] = sum / band_[4 * k];
        }
        for (std::size_t k = 0; k < free_; ++k)
        {
            if (!std::isfinite(step_[k]))
                return false;
            step_[k] = -step_[k];
        }
        return true;
    }

    inline double ChainLevenbergMarquardt::modelDecrease() const
    {
        double decrease = 0.0;
        for (std::size_t i = 0; i < segments_; ++i)
        {
            const double *J = &jacobian_[RESIDUALS * 4 * i];
            const double *r = &residuals_[RESIDUALS * i];
            double dz[4];
            for (int c = 0; c < 4; ++c)
            {
                const std::ptrdiff_t k = freeIndex(i, c);
                dz[c] = k < 0 ? 0.0 : step_[static_cast<std::size_t>(k)];
            }
            for (int row = 0; row < RESIDUALS; ++row)
            {
                const double m =
                    J[4 * row] * dz[0] + J[4 * row + 1] * dz[1] + J[4 * row + 2] * dz[2] + J[4 * row + 3] * dz[3];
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

    inline double ChainLevenbergMarquardt::trialCost(const std::vector<double> &x, double alpha)
    {
        std::copy(x.begin(), x.end(), candidate_.begin());
        double *c = candidate_.data() + offset_;
        for (std::size_t k = 0; k < free_; ++k)
            c[k] = std::max(c[k] + alpha * step_[k], lower_[k]);
        double cost = 0.0;
        return evaluate(candidate_.data(), cost, false) ? cost : INFINITY;
    }

    inline double ChainLevenbergMarquardt::lineSearch(const std::vector<double> &x, double cost)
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
        for (int tries = 1; !(value <= cost + SUFFICIENT_DECREASE * slope * alpha); ++tries)
        {
            const double next = 0.5 * alpha;
            if (tries >= MAX_LINE_SEARCH_TRIES || next * stepMax < MIN_LINE_SEARCH_STEP)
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
} // namespace lastmile::timing
