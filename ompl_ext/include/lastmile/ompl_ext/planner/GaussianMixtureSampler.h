#pragma once

#include <vector>

#include <Eigen/Core>
#include <ompl/util/RandomNumbers.h>

namespace lastmile
{
    /**
     * \brief The paper's Gaussian mixture (its Algorithm 2): equal-weight isotropic 2-D Gaussians of
     * standard deviation sigma centred on given points (the nodes of the potentially shortest path).
     */
    class GaussianMixtureSampler
    {
    public:
        /** \throws std::invalid_argument unless sigma is positive and finite */
        explicit GaussianMixtureSampler(double sigma);

        void setCentres(std::vector<Eigen::Vector2d> centres) { centres_ = std::move(centres); }
        const std::vector<Eigen::Vector2d> &centres() const { return centres_; }
        double sigma() const { return sigma_; }

        /** \brief A sample: a centre drawn uniformly, plus N(0, sigma^2) in x and y. \throws std::logic_error without
         * centres */
        Eigen::Vector2d sample(ompl::RNG &rng) const;

    private:
        double sigma_;
        std::vector<Eigen::Vector2d> centres_;
    };
} // namespace lastmile
