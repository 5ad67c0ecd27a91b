#pragma once

#include <vector>

#include <Eigen/Core>

#include "lastmile/core/MovingObstacle.h"

namespace lastmile::timing
{
    /**
     * \brief One detection of a moving obstacle, as a perception stack reports it: no identity, a
     * noisy centre position, the shape (a box or a disk) and, for a box, its orientation. A box is
     * symmetric under a half turn, so a heading off by pi describes the same box.
     */
    struct Detection
    {
        Eigen::Vector2d position{Eigen::Vector2d::Zero()}; ///< m
        ObstacleShape shape;
        double heading{0.0}; ///< rad; meaningful for boxes only
    };

    /** \brief All detections of one sensor scan, taken at time \e t. */
    struct DetectionScan
    {
        double t{0.0};
        std::vector<Detection> detections;
    };
} // namespace lastmile::timing
