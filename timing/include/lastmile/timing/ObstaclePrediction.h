#pragma once

#include <memory>
#include <vector>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/Pose2.h"

namespace lastmile::timing
{
    /** \brief One piece of piecewise-linear obstacle motion: pose0 at t0 to pose1 at t1 (t0 < t1). */
    struct MotionSegment
    {
        double t0{0.0};
        double t1{0.0};
        Pose2 pose0;
        Pose2 pose1;
    };

    /**
     * \brief A predicted moving obstacle: a shape, a piecewise-linear motion and an uncertainty
     * radius that grows with prediction time.
     *
     * The obstacle at time t occupies its shape at poseAt(t), dilated by uncertaintyRadius(t).
     * Implementations: ScriptedObstaclePrediction (known trajectories) and
     * ConstantVelocityPrediction (a tracker's estimate with growing position covariance).
     */
    class ObstaclePrediction
    {
    public:
        virtual ~ObstaclePrediction() = default;

        /** \brief Disk or box, centred on the pose. */
        virtual const ObstacleShape &shape() const = 0;

        /** \brief Motion pieces covering [ta, tb] without gaps, in time order (stationary pieces allowed). */
        virtual std::vector<MotionSegment> segments(double ta, double tb) const = 0;

        /** \brief Mean pose at time t. */
        virtual Pose2 poseAt(double t) const = 0;

        /** \brief Extra radius at time t, m; must be non-decreasing in t. Zero for exact predictions. */
        virtual double uncertaintyRadius(double t) const = 0;

        /** \brief True when uncertaintyRadius() is not identically zero. */
        virtual bool hasUncertainty() const = 0;

        /**
         * \brief The covering circles of the shape in the obstacle frame: along-heading offsets and
         * one radius (a disk: one circle; a box: CircleFootprint's one or three circles).
         */
        void coveringCircles(std::vector<double> &offsets, double &radius) const;
    };

    /** \brief The obstacles a timing problem is solved against. */
    using ObstacleList = std::vector<std::shared_ptr<const ObstaclePrediction>>;
} // namespace lastmile::timing
