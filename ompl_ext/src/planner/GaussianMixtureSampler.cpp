#include "lastmile/ompl_ext/planner/GaussianMixtureSampler.h"

#include <cmath>
#include <stdexcept>

namespace lastmile
{
    GaussianMixtureSampler::GaussianMixtureSampler(double sigma) : sigma_(sigma)
    {
        if (!std::isfinite(sigma) || !(sigma > 0.0))
            throw std::invalid_argument("GaussianMixtureSampler: sigma must be a positive number");
    }

    Eigen::Vector2d GaussianMixtureSampler::sample(ompl::RNG &rng) const
    {
        if (centres_.empty())
            throw std::logic_error("GaussianMixtureSampler: no centres");
        const int i = rng.uniformInt(0, static_cast<int>(centres_.size()) - 1);
        return centres_[static_cast<std::size_t>(i)] +
               Eigen::Vector2d(rng.gaussian(0.0, sigma_), rng.gaussian(0.0, sigma_));
    }
} // namespace lastmile
