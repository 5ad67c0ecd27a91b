#include "lastmile/timing/ManeuverEnvelopePrediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lastmile::timing
{
    namespace
    {
        /** The integral of 2 sin(min(w t, pi) / 2) over [0, tau]: the most a unit-speed mover turning at
            most w can fall away from its straight line by tau. */
        double headingDeviationIntegral(double w, double tau)
        {
            if (w <= 0.0)
                return 0.0;
            const double halfTurn = M_PI / w; // the time to face the other way
            if (tau <= halfTurn)
                return 4.0 / w * (1.0 - std::cos(0.5 * w * tau));
            return 4.0 / w + 2.0 * (tau - halfTurn);
        }

        /** The mean speed over the first second after \e t of \e p's motion. */
        double meanSpeedAfter(const ObstaclePrediction &p, double t)
        {
            const Pose2 a = p.poseAt(t), b = p.poseAt(t + 1.0);
            return std::hypot(b.x - a.x, b.y - a.y);
        }
    } // namespace

    double maneuverRadius(double speed, double tau, const ManeuverLimits &limits)
    {
        const double look = std::clamp(tau, 0.0, limits.horizon);
        return 0.5 * limits.accel * look * look + speed * headingDeviationIntegral(limits.yawRate, look);
    }

    ManeuverEnvelopePrediction::ManeuverEnvelopePrediction(std::shared_ptr<const ObstaclePrediction> base, double tObs,
                                                           const ManeuverLimits &limits)
        : base_(std::move(base)), tObs_(tObs), limits_(limits), speed_(0.0)
    {
        if (!base_)
            throw std::invalid_argument("maneuver envelope: null prediction");
        if (!std::isfinite(tObs))
            throw std::invalid_argument("maneuver envelope: non-finite observation time");
        if (!(limits.yawRate >= 0.0) || !(limits.accel >= 0.0) || !(limits.horizon >= 0.0) ||
            !std::isfinite(limits.yawRate) || !std::isfinite(limits.accel) || !std::isfinite(limits.horizon))
            throw std::invalid_argument(
                "maneuver envelope: yaw rate, acceleration and horizon must be finite and >= 0");
        speed_ = meanSpeedAfter(*base_, tObs_);
    }

    double ManeuverEnvelopePrediction::uncertaintyRadius(double t) const
    {
        return base_->uncertaintyRadius(t) + maneuverRadius(speed_, t - tObs_, limits_);
    }
} // namespace lastmile::timing
