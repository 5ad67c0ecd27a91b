#include "lastmile/ompl_ext/planner/CurveBiRRTSampler.h"

#include <cmath>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile
{
    namespace
    {
        /** Factor by which the sampling ellipse's semi-major axis grows when the trees stall. */
        constexpr double ELLIPSE_GROWTH_FACTOR = 1.25;
        /** Rejection tries to keep an ellipse sample inside the bounds and where the middle circle fits. */
        constexpr int MAX_SAMPLE_TRIES = 50;

        bool insideBounds(const Eigen::Vector2d &p, const ompl::base::RealVectorBounds &b)
        {
            return !(p.x() < b.low[0] || p.x() > b.high[0] || p.y() < b.low[1] || p.y() > b.high[1]);
        }
    } // namespace

    void CurveBiRRTSampler::startEllipse(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2, double eccentricity,
                                         double minSemiMajor)
    {
        ellipseFoci_ = {f1, f2};
        eccentricity_ = eccentricity;
        ellipse_ = std::make_unique<EllipseSampler>(f1, f2, eccentricity, minSemiMajor);
        focused_ = false;
    }

    void CurveBiRRTSampler::focusEllipse(double bestLength)
    {
        ellipse_ =
            std::make_unique<EllipseSampler>(EllipseSampler::informedSet(ellipseFoci_[0], ellipseFoci_[1], bestLength));
        focused_ = true;
    }

    void CurveBiRRTSampler::growEllipse(const ompl::base::RealVectorBounds &bounds)
    {
        // The ellipse is a guess of where the path lies, not an informed set (no path is known yet): when
        // the trees stall inside it (a U-turn wider than the ellipse, a way round outside it), it grows
        // until it covers the whole bounds, which keeps the sampling complete.
        // An informed set holds every shorter path already: growing it would only dilute the samples.
        const double diagonal = std::hypot(bounds.high[0] - bounds.low[0], bounds.high[1] - bounds.low[1]);
        if (focused_ || ellipse_->semiMinor() >= diagonal)
            return;
        ellipse_ = std::make_unique<EllipseSampler>(ellipseFoci_[0], ellipseFoci_[1], eccentricity_,
                                                    ELLIPSE_GROWTH_FACTOR * ellipse_->semiMajor());
    }

    void CurveBiRRTSampler::ensureMixture(double sigma)
    {
        if (!mixture_)
            mixture_ = std::make_unique<GaussianMixtureSampler>(sigma);
    }

    void CurveBiRRTSampler::resetMixture()
    {
        mixture_.reset();
        mixtureStale_ = true;
    }

    Eigen::Vector2d CurveBiRRTSampler::drawFromMixture(ompl::RNG &rng, const CentresFunction &centres)
    {
        if (mixtureStale_)
        {
            mixture_->setCentres(centres());
            mixtureStale_ = false;
        }
        const Sample s{mixture_->sample(rng), true};
        keepSample(s);
        return s.point;
    }

    Eigen::Vector2d CurveBiRRTSampler::drawFromEllipse(ompl::RNG &rng, const ompl::base::RealVectorBounds &bounds,
                                                       const CollisionWorld *world)
    {
        Sample s;
        for (int i = 0; i < MAX_SAMPLE_TRIES; ++i)
        {
            s.point = ellipse_->sample(rng);
            if (!insideBounds(s.point, bounds))
                continue;
            // A point where not even the car's middle circle fits is no place to grow towards: in a
            // corridor or a parking lot most of the ellipse is wall.
            if (!world || world->isCircleFree(Circle{s.point, world->footprint().radius()}))
                break;
        }
        keepSample(s);
        return s.point;
    }

    void CurveBiRRTSampler::clear()
    {
        samples_.clear();
        sampleCount_ = 0;
        sampleStride_ = 1;
        resetEllipse();
        resetMixture();
    }

    void CurveBiRRTSampler::keepSample(const Sample &s)
    {
        if (sampleCount_++ % sampleStride_ != 0)
            return;
        samples_.push_back(s);
        if (samples_.size() < MAX_KEPT_SAMPLES)
            return;
        // Keep every other one: the kept samples are then those drawn at multiples of the doubled stride.
        std::deque<Sample> thinned;
        for (std::size_t k = 0; k < samples_.size(); k += 2)
            thinned.push_back(samples_[k]);
        samples_.swap(thinned);
        sampleStride_ *= 2;
    }
} // namespace lastmile
