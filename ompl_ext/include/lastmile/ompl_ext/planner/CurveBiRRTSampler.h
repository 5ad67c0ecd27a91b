#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ompl/base/spaces/RealVectorBounds.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/ompl_ext/planner/EllipseSampler.h"
#include "lastmile/ompl_ext/planner/GaussianMixtureSampler.h"

namespace lastmile
{
    class CollisionWorld;

    /**
     * \brief CurveBiRRT's sample points (the paper's Algorithm 2): uniform in an ellipse with foci start
     * and goal (kept inside the bounds and where the car's middle circle fits, grown when the trees
     * stall), or from a Gaussian mixture on the nodes of the potentially shortest path; CurveBiRRT
     * decides which. Every drawn sample is counted and an evenly thinned subset is kept for pictures.
     *
     * Errors: preconditions only (an ellipse before drawing from it); nothing is thrown in a solve.
     */
    class CurveBiRRTSampler
    {
    public:
        /** \brief A drawn sample, as kept for pictures. */
        struct Sample
        {
            Eigen::Vector2d point;
            bool fromMixture{false}; ///< drawn from the Gaussian mixture (else the ellipse)
        };

        /** \brief The centres of the mixture: the nodes of the potentially shortest path. */
        using CentresFunction = std::function<std::vector<Eigen::Vector2d>()>;

        /** \brief samples() is thinned when it reaches this many (see samples()). */
        static constexpr std::size_t MAX_KEPT_SAMPLES = 100000;

        bool hasEllipse() const { return ellipse_ != nullptr; }
        /** \brief The sampling ellipse with foci \e f1, \e f2 (see EllipseSampler). */
        void startEllipse(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2, double eccentricity,
                          double minSemiMajor);
        /**
         * \brief Grow the ellipse's semi-major axis by ELLIPSE_GROWTH_FACTOR unless its semi-minor axis
         * already spans the diagonal of \e bounds or it is an informed set (see focusEllipse()).
         */
        void growEllipse(const ompl::base::RealVectorBounds &bounds);
        /**
         * \brief Sample the informed set of a path of length \e bestLength between the ellipse's foci from now
         * on (EllipseSampler::informedSet()); it is not grown. Needs an ellipse.
         */
        void focusEllipse(double bestLength);
        /** \brief Forget the ellipse (rebuilt by the next solve with the current eccentricity). */
        void resetEllipse()
        {
            ellipse_.reset();
            focused_ = false;
        }

        /** \brief A mixture of standard deviation \e sigma unless one exists. */
        void ensureMixture(double sigma);
        /** \brief Forget the mixture (and its centres). */
        void resetMixture();
        /** \brief The potentially shortest path changed: the mixture's centres are recomputed when next drawn from. */
        void markMixtureStale() { mixtureStale_ = true; }

        /** \brief A point from the mixture (its centres from \e centres first when stale). */
        Eigen::Vector2d drawFromMixture(ompl::RNG &rng, const CentresFunction &centres);
        /**
         * \brief A point of the ellipse inside \e bounds where the car's middle circle is free in \e world
         * (up to MAX_SAMPLE_TRIES tries, then the last one; \e world null: no free-space test).
         */
        Eigen::Vector2d drawFromEllipse(ompl::RNG &rng, const ompl::base::RealVectorBounds &bounds,
                                        const CollisionWorld *world);

        /** \brief Forget the samples, the ellipse and the mixture. */
        void clear();

        /** \brief See CurveBiRRT::samples(). */
        const std::deque<Sample> &samples() const { return samples_; }
        std::size_t sampleCount() const { return sampleCount_; }

    private:
        /** \brief Counts \e s and keeps it when it falls on the stride (bounded memory, see CurveBiRRT::samples()). */
        void keepSample(const Sample &s);

        std::unique_ptr<EllipseSampler> ellipse_;
        std::array<Eigen::Vector2d, 2> ellipseFoci_; ///< start and goal root positions
        double eccentricity_{0.6};
        bool focused_{false}; ///< the ellipse is the informed set of a known path
        std::unique_ptr<GaussianMixtureSampler> mixture_;
        bool mixtureStale_{true};
        std::deque<Sample> samples_;  ///< the samples drawn at multiples of sampleStride_
        std::size_t sampleCount_{0};  ///< samples drawn since clear()
        std::size_t sampleStride_{1}; ///< a power of 2
    };
} // namespace lastmile
