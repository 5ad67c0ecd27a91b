#include "lastmile/timing/tracking/PredictionUncertainty.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lastmile::timing
{
    double largestEigenvalue2(const Eigen::Matrix2d &m)
    {
        const double mean = 0.5 * (m(0, 0) + m(1, 1));
        const double half = 0.5 * (m(0, 0) - m(1, 1));
        const double off = 0.5 * (m(0, 1) + m(1, 0));
        return mean + std::hypot(half, off);
    }

    PredictionUncertainty boundPredictionUncertainty(const Eigen::Matrix4d &covariance, double processNoiseDensity,
                                                     double referenceTime, double horizon)
    {
        if (!covariance.allFinite())
            throw std::invalid_argument("prediction uncertainty: non-finite covariance");
        if (!(processNoiseDensity >= 0.0) || !std::isfinite(processNoiseDensity))
            throw std::invalid_argument("prediction uncertainty: process noise density must be finite and >= 0");
        if (!(referenceTime > 0.0) || !std::isfinite(referenceTime) || !(horizon > 0.0) || !std::isfinite(horizon))
            throw std::invalid_argument("prediction uncertainty: reference time and horizon must be finite and > 0");
        const double a2 = std::max(0.0, largestEigenvalue2(covariance.topLeftCorner<2, 2>()));
        const double b2 = std::max(0.0, largestEigenvalue2(covariance.bottomRightCorner<2, 2>()));
        const double a = std::sqrt(a2), b = std::sqrt(b2);
        double s0sq = a2, srsq = b2;
        if (a > 0.0 && b > 0.0)
        {
            const double c = b * referenceTime / a;
            s0sq = (1.0 + c) * a2;
            srsq = (1.0 + 1.0 / c) * b2;
        }
        srsq += processNoiseDensity * horizon / 3.0;
        return {std::sqrt(s0sq), std::sqrt(srsq)};
    }
} // namespace lastmile::timing
