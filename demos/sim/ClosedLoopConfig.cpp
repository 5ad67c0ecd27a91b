#include "sim/ClosedLoopConfig.h"

#include <cmath>

namespace lastmile::sim
{
    namespace
    {
        bool positive(double v)
        {
            return std::isfinite(v) && v > 0.0;
        }
        bool nonNegative(double v)
        {
            return std::isfinite(v) && v >= 0.0;
        }
    } // namespace

    std::string ClosedLoopConfig::validate() const
    {
        if (!positive(cycle))
            return "cycle must be a positive number of seconds";
        if (!positive(simulationStep) || simulationStep > 0.01 + 1e-12)
            return "simulationStep must be in (0, 0.01] s";
        const double ratio = cycle / simulationStep;
        if (std::abs(ratio - std::round(ratio)) > 1e-9)
            return "simulationStep must divide cycle";
        if (!positive(timingHorizon))
            return "timingHorizon must be positive";
        if (!nonNegative(uncertaintyCapTime))
            return "uncertaintyCapTime must be >= 0";
        if (!nonNegative(uncertaintyInflation))
            return "uncertaintyInflation must be >= 0";
        if (!nonNegative(replanTimer))
            return "replanTimer must be >= 0";
        if (!positive(initialPlanTime) || !positive(replanPlanTime) || !positive(standingPlanTime))
            return "initialPlanTime, replanPlanTime and standingPlanTime must be positive";
        if (!nonNegative(stoppedSpeed) || !nonNegative(stoppedInflation) || !nonNegative(stoppedDriveOffClearance))
            return "stoppedSpeed, stoppedInflation and stoppedDriveOffClearance must be >= 0";
        if (!(stoppedReleaseSpeed >= stoppedSpeed) || !std::isfinite(stoppedReleaseSpeed))
            return "stoppedReleaseSpeed must be finite and >= stoppedSpeed";
        if (!positive(keepHorizon))
            return "keepHorizon must be positive";
        if (!nonNegative(corridorTrackAge))
            return "corridorTrackAge must be >= 0";
        if (!nonNegative(replanGain))
            return "replanGain must be >= 0";
        if (!nonNegative(replanRetry) || !nonNegative(replanBackoffMax))
            return "replanRetry and replanBackoffMax must be >= 0";
        if (!nonNegative(corridor.horizon))
            return "corridor.horizon must be >= 0";
        if (!positive(corridor.slowSpeed))
            return "corridor.slowSpeed must be positive";
        if (!nonNegative(corridor.slack) || !nonNegative(corridor.margin))
            return "corridor.slack and corridor.margin must be >= 0";
        if (!positive(phantom.speed) || !positive(phantom.length) || !positive(phantom.width) ||
            !positive(phantom.step) || !nonNegative(phantom.maxShift) || !nonNegative(phantom.margin))
            return "phantom: speed, length, width and step must be positive, maxShift and margin >= 0";
        if (!positive(partialReplanDistance))
            return "partialReplanDistance must be positive";
        if (!positive(escapePlanTime))
            return "escapePlanTime must be positive";
        if (!nonNegative(escapeGain))
            return "escapeGain must be >= 0";
        if (!positive(creepDistance))
            return "creepDistance must be positive";
        if (!nonNegative(startupDelay))
            return "startupDelay must be >= 0";
        if (!(missProbability >= 0.0 && missProbability < 1.0))
            return "missProbability must be in [0, 1)";
        if (!nonNegative(noiseScale) || !std::isfinite(noiseScale))
            return "noiseScale must be finite and >= 0";
        return {};
    }
} // namespace lastmile::sim
