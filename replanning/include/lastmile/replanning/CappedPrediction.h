#pragma once

#include <memory>

#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::replanning
{
    /**
     * \brief A prediction whose uncertainty radius stops growing at \e capTime and is grown by
     * \e inflation: radius(t) = min(base(t), base(capTime)) + inflation (still non-decreasing).
     */
    class CappedPrediction : public timing::ObstaclePrediction
    {
    public:
        CappedPrediction(std::shared_ptr<const timing::ObstaclePrediction> base, double capTime, double inflation);

        const ObstacleShape &shape() const override { return base_->shape(); }
        std::vector<timing::MotionSegment> segments(double ta, double tb) const override
        {
            return base_->segments(ta, tb);
        }
        Pose2 poseAt(double t) const override { return base_->poseAt(t); }
        double uncertaintyRadius(double t) const override;
        bool hasUncertainty() const override { return inflation_ > 0.0 || base_->hasUncertainty(); }

    private:
        std::shared_ptr<const timing::ObstaclePrediction> base_;
        double capRadius_;
        double inflation_;
    };
} // namespace lastmile::replanning
