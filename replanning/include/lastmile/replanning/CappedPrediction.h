#pragma once

#include <cmath>
#include <memory>

#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::replanning
{
    /**
     * \brief A prediction whose uncertainty radius stops growing at \e capTime, is grown by
     * \e inflation and is at most \e maxRadius (>= 0): radius(t) = min(min(base(t), base(capTime)) +
     * inflation, maxRadius) (still non-decreasing).
     */
    class CappedPrediction : public timing::ObstaclePrediction
    {
    public:
        CappedPrediction(std::shared_ptr<const timing::ObstaclePrediction> base, double capTime, double inflation,
                         double maxRadius = HUGE_VAL);

        const ObstacleShape &shape() const override { return base_->shape(); }
        std::vector<timing::MotionSegment> segments(double ta, double tb) const override
        {
            return base_->segments(ta, tb);
        }
        Pose2 poseAt(double t) const override { return base_->poseAt(t); }
        double uncertaintyRadius(double t) const override;
        bool hasUncertainty() const override
        {
            return maxRadius_ > 0.0 && (inflation_ > 0.0 || base_->hasUncertainty());
        }

    private:
        std::shared_ptr<const timing::ObstaclePrediction> base_;
        double capRadius_;
        double inflation_;
        double maxRadius_;
    };
} // namespace lastmile::replanning
