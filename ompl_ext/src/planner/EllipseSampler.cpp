#include "lastmile/ompl_ext/planner/EllipseSampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lastmile
{
    EllipseSampler::EllipseSampler(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2, double eccentricity,
                                   double minSemiMajor)
        : f1_(f1), f2_(f2)
    {
        if (!f1.allFinite() || !f2.allFinite())
            throw std::invalid_argument("EllipseSampler: foci must be finite");
        if (!(eccentricity > 0.0 && eccentricity < 1.0))
            throw std::invalid_argument("EllipseSampler: eccentricity must be in (0, 1)");
        if (!std::isfinite(minSemiMajor) || !(minSemiMajor > 0.0))
            throw std::invalid_argument("EllipseSampler: minimum semi-major axis must be a positive number");
        centre_ = 0.5 * (f1 + f2);
        const double c = 0.5 * (f2 - f1).norm();
        axis_ = c > 0.0 ? Eigen::Vector2d((f2 - f1) / (2.0 * c)) : Eigen::Vector2d(1.0, 0.0);
        a_ = std::max(c / eccentricity, minSemiMajor);
        b_ = std::sqrt(a_ * a_ - c * c);
    }

    EllipseSampler EllipseSampler::informedSet(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2,
                                               double transverseDiameter)
    {
        if (!std::isfinite(transverseDiameter) || !(transverseDiameter > 0.0))
            throw std::invalid_argument("EllipseSampler: transverse diameter must be a positive number");
        EllipseSampler e(f1, f2, 0.5, 0.5 * transverseDiameter);
        // A path is never shorter than the chord; rounding may make its length a hair shorter.
        const double c = 0.5 * (f2 - f1).norm();
        e.a_ = std::max(0.5 * transverseDiameter, c);
        e.b_ = std::sqrt(e.a_ * e.a_ - c * c);
        return e;
    }

    Eigen::Vector2d EllipseSampler::sample(ompl::RNG &rng) const
    {
        // Uniform in the unit disk (radius sqrt(u)), then stretched: the stretch keeps uniformity.
        const double rho = std::sqrt(rng.uniform01());
        const double phi = rng.uniformReal(-M_PI, M_PI);
        const double u = a_ * rho * std::cos(phi), v = b_ * rho * std::sin(phi);
        const Eigen::Vector2d normal(-axis_.y(), axis_.x());
        return centre_ + u * axis_ + v * normal;
    }

    bool EllipseSampler::contains(const Eigen::Vector2d &p) const
    {
        return (p - f1_).norm() + (p - f2_).norm() <= 2.0 * a_ * (1.0 + 1e-12) + 1e-12;
    }
} // namespace lastmile
