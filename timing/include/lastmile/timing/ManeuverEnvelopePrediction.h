#pragma once

#include <memory>
#include <vector>

#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::timing
{
    /** \brief What a mover may do beyond its constant-velocity line: the most turn rate and speed change. */
    struct ManeuverLimits
    {
        double yawRate{0.0}; ///< rad/s, the most turn rate either way
        double accel{0.0};   ///< m/s^2, the most speed change either way (the speed stays >= 0)
        double horizon{0.0}; ///< s, the envelope stops growing after this look-ahead (0: no envelope)

        /** \brief True when the envelope is not identically zero. */
        bool active() const { return horizon > 0.0 && (yawRate > 0.0 || accel > 0.0); }
    };

    /**
     * \brief The farthest a mover of \e speed can be, \e tau after an observation, from where constant
     * velocity puts it, when it turns at most limits.yawRate and changes speed at most limits.accel:
     * accel tau^2 / 2 (the speed change) plus speed times the integral of |e(phi(t)) - e(0)| =
     * 2 sin(min(yawRate t, pi) / 2) over [0, tau] (the heading change). An upper bound by the triangle
     * inequality, reached by a turn at full rate at constant speed (the second term alone) or by full
     * braking straight on (the first alone). tau is clamped to [0, limits.horizon].
     */
    double maneuverRadius(double speed, double tau, const ManeuverLimits &limits);

    /**
     * \brief A prediction grown by what its mover can do: the base's mean motion and shape, its
     * uncertainty radius plus maneuverRadius() of the speed at \e tObs and the look-ahead t - tObs.
     * The constant-velocity line of a tracker says where a mover goes if it keeps going; this covers
     * it turning or braking within the limits (a car that turns off, a pedestrian who turns back).
     */
    class ManeuverEnvelopePrediction : public ObstaclePrediction
    {
    public:
        /** \throws std::invalid_argument for a null base, a non-finite tObs or negative limits */
        ManeuverEnvelopePrediction(std::shared_ptr<const ObstaclePrediction> base, double tObs,
                                   const ManeuverLimits &limits);

        const ObstacleShape &shape() const override { return base_->shape(); }
        std::vector<MotionSegment> segments(double ta, double tb) const override { return base_->segments(ta, tb); }
        Pose2 poseAt(double t) const override { return base_->poseAt(t); }
        double uncertaintyRadius(double t) const override;
        bool hasUncertainty() const override { return limits_.active() || base_->hasUncertainty(); }

        /** \brief The mover's speed at tObs (from the base's mean motion), m/s. */
        double speed() const { return speed_; }

    private:
        std::shared_ptr<const ObstaclePrediction> base_;
        double tObs_;
        ManeuverLimits limits_;
        double speed_;
    };
} // namespace lastmile::timing
