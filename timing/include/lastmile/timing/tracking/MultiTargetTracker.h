#pragma once

#include <memory>
#include <vector>

#include "lastmile/timing/ConstantVelocityPrediction.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/tracking/Detection.h"
#include "lastmile/timing/tracking/Track.h"
#include "lastmile/timing/tracking/TrackerConfig.h"

namespace lastmile::timing
{
    /**
     * \brief Global-nearest-neighbour multi-target tracker of anonymous position detections.
     *
     * Each scan: every track's filter is predicted to the scan time; detections are gated by the
     * squared Mahalanobis distance (gateThreshold) and, if requireSameShapeType, by shape type; the
     * gated costs d^2 go to the optimal assignment (solveAssignment) where leaving a track unmatched
     * costs gateThreshold, so any gated pair beats two unmatched items. Matched tracks are updated;
     * unmatched tracks miss (and coast: their covariance keeps growing); unmatched detections give
     * birth to tentative tracks. Then the lifecycle rules of TrackerConfig confirm and delete tracks.
     */
    class MultiTargetTracker
    {
    public:
        /** \throws std::invalid_argument for a bad config */
        explicit MultiTargetTracker(const TrackerConfig &config = TrackerConfig());

        /**
         * \brief Process one scan. Scan times must not decrease.
         * \throws std::invalid_argument for a non-finite or decreasing time, or a detection with a
         *         non-finite position or a non-positive shape size
         */
        void processScan(const DetectionScan &scan);

        /** \brief All live tracks, tentative and confirmed, in birth order. */
        const std::vector<Track> &tracks() const { return tracks_; }

        /** \brief The confirmed tracks, in birth order. */
        std::vector<const Track *> confirmedTracks() const;

        /**
         * \brief The constant-velocity prediction of one track from the last scan time: pose = the
         * filter's position, heading = velocity direction (or the reported box orientation when
         * slow), uncertainty from boundPredictionUncertainty(). For a three-circle box, a heading
         * error dtheta moves the end circles by up to (l/3)|dtheta|; that is added to sigma0 in
         * quadrature with the heading's standard deviation (velocity-derived: sigma_v / speed,
         * capped at 1 rad; reported: reportedHeadingStd). A standing track
         * (Track::standing, TrackerConfig::standingSpeed) is predicted to stand: zero velocity, its
         * speed estimate added to the uncertainty's growth rate over k.
         */
        ConstantVelocityPrediction prediction(const Track &track) const;

        /** \brief Predictions of every confirmed track: the moving obstacles of the safe-interval computation. */
        ObstacleList predictions() const;

        /** \brief Time of the last processed scan (-infinity before the first). */
        double lastScanTime() const { return lastScanTime_; }

        const TrackerConfig &config() const { return config_; }

    private:
        bool gateAllows(const Track &track, const Detection &d) const;
        void birth(const Detection &d, double t);
        void applyLifecycle();

        TrackerConfig config_;
        std::vector<Track> tracks_;
        double lastScanTime_;
        int nextId_{1};
    };
} // namespace lastmile::timing
