#pragma once

#include <cstdint>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/timing/tracking/ConstantVelocityKalmanFilter.h"

namespace lastmile::timing
{
    /** \brief One target hypothesis of MultiTargetTracker. */
    struct Track
    {
        enum class Status
        {
            Tentative, ///< born from an unassigned detection, not yet trusted
            Confirmed  ///< confirmHits hits within confirmWindow scans
        };

        int id{0}; ///< unique per tracker, in birth order
        Status status{Status::Tentative};
        ConstantVelocityKalmanFilter filter{1.0, 1.0};
        ObstacleShape shape;         ///< the last associated detection's shape
        double reportedHeading{0.0}; ///< the last associated detection's box orientation, rad
        double bornAt{0.0};          ///< s
        double lastHitAt{0.0};       ///< s
        int hits{0};                 ///< total associated detections
        int consecutiveMisses{0};
        /** Hit history of the last scans, newest in bit 0 (tentative tracks' M-of-N test). */
        std::uint32_t hitHistory{0};
        int scansSinceBirth{0}; ///< scans processed since (and including) the birth scan
        /** Predicted to stand: set when the speed estimate falls below TrackerConfig::standingSpeed,
            cleared when it exceeds TrackerConfig::standingReleaseSpeed (hysteresis). */
        bool standing{false};

        bool confirmed() const { return status == Status::Confirmed; }
    };
} // namespace lastmile::timing
