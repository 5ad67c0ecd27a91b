#pragma once

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::timing
{
    /**
     * \brief A known (scripted) obstacle trajectory, e.g. a scenario's ground truth: exact, no
     * uncertainty. Before the first waypoint the obstacle stands at the first, after the last at the last.
     */
    class ScriptedObstaclePrediction : public ObstaclePrediction
    {
    public:
        /** \throws std::invalid_argument for an empty trajectory or a non-positive shape size */
        explicit ScriptedObstaclePrediction(MovingObstacle obstacle);

        const ObstacleShape &shape() const override { return obstacle_.shape; }
        std::vector<MotionSegment> segments(double ta, double tb) const override;
        Pose2 poseAt(double t) const override { return obstacle_.trajectory.poseAt(t); }
        double uncertaintyRadius(double /*t*/) const override { return 0.0; }
        bool hasUncertainty() const override { return false; }

        /** \brief A copy with every waypoint time shifted by \e tau. */
        ScriptedObstaclePrediction shifted(double tau) const;

    private:
        MovingObstacle obstacle_;
    };
} // namespace lastmile::timing
