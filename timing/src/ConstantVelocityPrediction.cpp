#include "lastmile/timing/ConstantVelocityPrediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lastmile::timing
{
    ConstantVelocityPrediction::ConstantVelocityPrediction(ObstacleShape shape, double tObs, const Pose2 &pose,
                                                           const Eigen::Vector2d &velocity, double sigma0,
                                                           double sigmaRate, double k)
        : shape_(shape), tObs_(tObs), pose_(pose), velocity_(velocity), sigma0_(sigma0), sigmaRate_(sigmaRate), k_(k)
    {
        const bool sizeOk = shape.type == ObstacleShape::Type::Disk
                                ? (shape.radius > 0.0 && std::isfinite(shape.radius))
                                : (shape.length > 0.0 && shape.width > 0.0 && std::isfinite(shape.length) &&
                                   std::isfinite(shape.width));
        if (!sizeOk)
            throw std::invalid_argument("constant-velocity prediction: shape sizes must be positive and finite");
        if (!std::isfinite(tObs) || !isFinite(pose) || !velocity.allFinite())
            throw std::invalid_argument("constant-velocity prediction: non-finite time, pose or velocity");
        if (!(sigma0 >= 0.0) || !(sigmaRate >= 0.0) || !(k >= 0.0) || !std::isfinite(sigma0) ||
            !std::isfinite(sigmaRate) || !std::isfinite(k))
            throw std::invalid_argument(
                "constant-velocity prediction: sigma0, sigmaRate and k must be finite and >= 0");
    }

    Pose2 ConstantVelocityPrediction::poseAt(double t) const
    {
        const double tau = std::max(0.0, t - tObs_);
        return {pose_.x + tau * velocity_.x(), pose_.y + tau * velocity_.y(), pose_.theta};
    }

    std::vector<MotionSegment> ConstantVelocityPrediction::segments(double ta, double tb) const
    {
        std::vector<MotionSegment> out;
        if (ta < tObs_)
        {
            const double end = std::min(tb, tObs_);
            out.push_back({ta, end, pose_, pose_});
            ta = end;
        }
        if (ta < tb)
            out.push_back({ta, tb, poseAt(ta), poseAt(tb)});
        return out;
    }

    double ConstantVelocityPrediction::uncertaintyRadius(double t) const
    {
        const double tau = std::max(0.0, t - tObs_);
        return k_ * std::sqrt(sigma0_ * sigma0_ + sigmaRate_ * sigmaRate_ * tau * tau);
    }
} // namespace lastmile::timing
