#include "lastmile/replanning/CappedPrediction.h"

#include <algorithm>
#include <stdexcept>

namespace lastmile::replanning
{
    CappedPrediction::CappedPrediction(std::shared_ptr<const timing::ObstaclePrediction> base, double capTime,
                                       double inflation)
        : base_(std::move(base)), capRadius_(0.0), inflation_(inflation)
    {
        if (!base_)
            throw std::invalid_argument("CappedPrediction: null prediction");
        capRadius_ = base_->uncertaintyRadius(capTime);
    }

    double CappedPrediction::uncertaintyRadius(double t) const
    {
        return std::min(base_->uncertaintyRadius(t), capRadius_) + inflation_;
    }
} // namespace lastmile::replanning
