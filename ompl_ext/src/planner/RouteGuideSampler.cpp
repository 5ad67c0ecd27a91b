#include "lastmile/ompl_ext/planner/RouteGuideSampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace lastmile
{
    RouteGuideSampler::RouteGuideSampler(std::vector<Eigen::Vector2d> route, double sigmaAlong, double sigmaAcross)
        : route_(std::move(route)), sigmaAlong_(sigmaAlong), sigmaAcross_(sigmaAcross)
    {
        if (route_.size() < 2)
            throw std::invalid_argument("RouteGuideSampler: a route needs at least two points");
        for (const double sigma : {sigmaAlong, sigmaAcross})
            if (!std::isfinite(sigma) || !(sigma > 0.0))
                throw std::invalid_argument("RouteGuideSampler: standard deviations must be positive numbers");
        cumulative_.assign(1, 0.0);
        for (std::size_t k = 1; k < route_.size(); ++k)
            cumulative_.push_back(cumulative_.back() + (route_[k] - route_[k - 1]).norm());
        if (!(length() > 0.0) || !std::isfinite(length()))
            throw std::invalid_argument("RouteGuideSampler: the route must have a positive, finite length");
    }

    Eigen::Vector2d RouteGuideSampler::sample(ompl::RNG &rng) const
    {
        const double s = rng.uniformReal(0.0, length());
        // The segment [k - 1, k] holding s (zero-length segments are never chosen: upper_bound skips them).
        const std::size_t k = std::min<std::size_t>(
            static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin()),
            route_.size() - 1);
        const Eigen::Vector2d segment = route_[k] - route_[k - 1];
        const double segmentLength = cumulative_[k] - cumulative_[k - 1];
        const Eigen::Vector2d tangent = segment / segmentLength;
        const Eigen::Vector2d normal(-tangent.y(), tangent.x());
        const Eigen::Vector2d onRoute = route_[k - 1] + tangent * (s - cumulative_[k - 1]);
        return onRoute + tangent * rng.gaussian(0.0, sigmaAlong_) + normal * rng.gaussian(0.0, sigmaAcross_);
    }
} // namespace lastmile
