#pragma once

#include "lastmile/core/Scenario.h"

namespace lastmile::timing
{
    /**
     * \brief Every parameter of MultiTargetTracker, with its default and why.
     *
     * The defaults suit the shipped scenarios: cars and pedestrians at <= 5 m/s, scanned at 10 Hz
     * with 0.1 m noise. See docs/tracking.md for the derivations.
     */
    struct TrackerConfig
    {
        /** White-acceleration spectral density q, m^2/s^3 per axis. It sets both how fast a track
            follows a manoeuvre and how fast the predictions' uncertainty grows (steady state at
            10 Hz, 0.1 m noise: radius 1.0 / 2.0 / 2.9 m at 1 / 2 / 3 s with k = 2.5; q = 0.5 would
            give 2.1 / 4.0 / 6.0 m). 0.1 keeps tracks on 0.7 m/s^2 turns and standing starts of the
            scripted obstacles (docs/tracking.md has the measured trade-off). */
        double processNoiseDensity{0.1};
        /** Measurement noise per axis, m (the scenario's sensing.position_noise_std). */
        double measurementStd{0.1};
        /** Prior standard deviation of a new track's velocity, m/s: covers targets up to ~3 sigma = 9 m/s. */
        double initialVelocityStd{3.0};
        /** Gate on the squared Mahalanobis distance: the chi-square(2) 99.9 % quantile, so a true
            detection falls outside it once in 1000 scans. */
        double gateThreshold{13.815510557964274};
        /** A tentative track is confirmed once it has confirmHits hits (its birth included) within its
            first confirmWindow scans, and deleted as soon as that can no longer happen. */
        int confirmHits{3};
        int confirmWindow{5};
        /** A confirmed track dies after this many consecutive scans without a detection (1 s at 10 Hz:
            with 20 % missed detections, a false drop has probability 0.2^10 ~ 1e-7 per scan). */
        int maxConsecutiveMisses{10};
        /** A track also dies when its position standard deviation (sqrt of the largest eigenvalue)
            exceeds this, m: it no longer says where the target is. */
        double maxPositionStd{2.0};
        /** A box's heading follows the estimated velocity when the speed exceeds this and twice its
            standard deviation, m/s; otherwise the last detection's reported orientation. */
        double minHeadingSpeed{0.5};
        /** Standard deviation of a detection's reported box orientation, rad (enters the prediction's sigma0). */
        double reportedHeadingStd{0.05};
        /** Detections of a disk are never associated with a box track and vice versa. */
        bool requireSameShapeType{true};
        /** The dilation factor k of ConstantVelocityPrediction: radius = k sigma. For a 2-D Gaussian
            whose covariance is bounded by sigma^2 I, P(|error| <= k sigma) >= 1 - exp(-k^2 / 2):
            k = 2.5 gives >= 95.6 %. */
        double predictionSigmaScale{2.5};
        /** The prediction time at which sigma(tau) is tight (PredictionUncertainty.h), s. */
        double predictionReferenceTime{2.0};
        /** The prediction time up to which the growth law bounds the Kalman covariance, s. */
        double predictionHorizon{3.0};

        /** A track whose speed estimate falls below this is predicted to stand, m/s (0: never), until
            its estimate exceeds standingReleaseSpeed. A stopped obstacle's velocity estimate is noise
            (0.05-0.3 m/s at 0.1 m noise); predicting it to move that way lets a car behind it creep on
            into it, and a single threshold flickers. The dropped speed is added to the uncertainty's
            growth, so the standing prediction still covers the estimated motion in the long run. */
        double standingSpeed{0.0};
        /** A standing track moves again when its speed estimate exceeds this, m/s; below standingSpeed
            it means standingSpeed (no hysteresis). */
        double standingReleaseSpeed{0.0};

        /** \brief The defaults with the scenario's noise std. */
        static TrackerConfig fromSensing(const SensingConfig &sensing);

        /** \throws std::invalid_argument naming the first bad field */
        void validate() const;
    };
} // namespace lastmile::timing
