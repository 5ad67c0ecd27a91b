#pragma once

#include <Eigen/Core>

#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::timing
{
    /**
     * \brief A tracker's constant-velocity prediction: observed at time \e tObs at \e pose with
     * velocity \e velocity; the position standard deviation grows as
     * sigma(tau) = sqrt(sigma0^2 + (sigmaRate tau)^2), tau = t - tObs (the position covariance of
     * a constant-velocity Kalman prediction with velocity uncertainty sigmaRate), and the obstacle
     * is dilated by k * sigma(t).
     *
     * Before tObs the obstacle is taken to stand at its observed pose with radius k * sigma0.
     */
    class ConstantVelocityPrediction : public ObstaclePrediction
    {
    public:
        /** \throws std::invalid_argument for non-finite or negative parameters */
        ConstantVelocityPrediction(ObstacleShape shape, double tObs, const Pose2 &pose, const Eigen::Vector2d &velocity,
                                   double sigma0, double sigmaRate, double k);

        const ObstacleShape &shape() const override { return shape_; }
        std::vector<MotionSegment> segments(double ta, double tb) const override;
        Pose2 poseAt(double t) const override;
        double uncertaintyRadius(double t) const override;
        bool hasUncertainty() const override { return k_ > 0.0 && (sigma0_ > 0.0 || sigmaRate_ > 0.0); }

    private:
        ObstacleShape shape_;
        double tObs_;
        Pose2 pose_;
        Eigen::Vector2d velocity_;
        double sigma0_, sigmaRate_, k_;
    };
} // namespace lastmile::timing
