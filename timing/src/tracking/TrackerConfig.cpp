#include "lastmile/timing/tracking/TrackerConfig.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lastmile::timing
{
    TrackerConfig TrackerConfig::fromSensing(const SensingConfig &sensing)
    {
        TrackerConfig c;
        // A noise-free simulated sensor still needs R > 0 for the filter: floor at 1 mm.
        c.measurementStd = std::max(sensing.positionNoiseStd, 1e-3);
        return c;
    }

    void TrackerConfig::validate() const
    {
        auto need = [](bool ok, const char *what)
        {
            if (!ok)
                throw std::invalid_argument(std::string("tracker config: ") + what);
        };
        auto finitePositive = [](double v) { return v > 0.0 && std::isfinite(v); };
        need(processNoiseDensity >= 0.0 && std::isfinite(processNoiseDensity),
             "processNoiseDensity must be finite and >= 0");
        need(finitePositive(measurementStd), "measurementStd must be finite and > 0");
        need(initialVelocityStd >= 0.0 && std::isfinite(initialVelocityStd),
             "initialVelocityStd must be finite and >= 0");
        need(finitePositive(gateThreshold), "gateThreshold must be finite and > 0");
        need(confirmWindow >= 1 && confirmWindow <= 32, "confirmWindow must be in [1, 32]");
        need(confirmHits >= 1 && confirmHits <= confirmWindow, "confirmHits must be in [1, confirmWindow]");
        need(maxConsecutiveMisses >= 1, "maxConsecutiveMisses must be >= 1");
        need(finitePositive(maxPositionStd), "maxPositionStd must be finite and > 0");
        need(minHeadingSpeed >= 0.0 && std::isfinite(minHeadingSpeed), "minHeadingSpeed must be finite and >= 0");
        need(reportedHeadingStd >= 0.0 && std::isfinite(reportedHeadingStd),
             "reportedHeadingStd must be finite and >= 0");
        need(predictionSigmaScale >= 0.0 && std::isfinite(predictionSigmaScale),
             "predictionSigmaScale must be finite and >= 0");
        need(finitePositive(predictionReferenceTime), "predictionReferenceTime must be finite and > 0");
        need(finitePositive(predictionHorizon), "predictionHorizon must be finite and > 0");
        need(standingSpeed >= 0.0 && std::isfinite(standingSpeed), "standingSpeed must be finite and >= 0");
        need(standingReleaseSpeed >= 0.0 && std::isfinite(standingReleaseSpeed),
             "standingReleaseSpeed must be finite and >= 0");
    }
} // namespace lastmile::timing
