#include "lastmile/replanning/CappedPrediction.h"

#include <algorithm>
#include <stdexcept>

namespace lastmile::replanning
{
    CappedPrediction::CappedPrediction(std::shared_ptr<const timing::ObstaclePrediction> base, double capTime,
                                       double inflation, double maxRadius)
        : base_(std::move(base)), capRadius_(0.0), inflation_(inflation), maxRadius_(maxRadius)
    {
        if (!base_)
            throw std::invalid_argument("CappedPrediction: null prediction");
        if (!(maxRadius_ >= 0.0))
            throw std::invalid_argument("CappedPrediction: maxRadius must be >= 0");
        capRadius_ = base_->uncertaintyRadius(capTime);
    }

    double CappedPrediction::uncertaintyRadius(double t) const
    {
        return std::min(std::min(base_->uncertaintyRadius(t), capRadius_) + inflation_, maxRadius_);
    }
} // namespace lastmile::replanning
