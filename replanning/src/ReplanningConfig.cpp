#include "lastmile/replanning/ReplanningConfig.h"

#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"

#include <cmath>
#include <stdexcept>

namespace lastmile::replanning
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
        bool usable(const timing::ManeuverLimits &m)
        {
            return nonNegative(m.yawRate) && nonNegative(m.accel) && nonNegative(m.horizon);
        }
    } // namespace

    timing::TrackerConfig replanningTrackerConfig()
    {
        timing::TrackerConfig tracker;
        // What the replan treats as static, the timing predicts to stand (no creeping on into it).
        tracker.standingSpeed = 0.3;
        tracker.standingReleaseSpeed = 0.6;
        return tracker;
    }

    std::string ReplanningConfig::validate() const
    {
        if (!positive(cycle))
            return "cycle must be a positive number of seconds";
        if (!positive(timingHorizon))
            return "timingHorizon must be positive";
        if (!nonNegative(uncertaintyCapTime) || !nonNegative(standingUncertaintyCapTime))
            return "uncertaintyCapTime and standingUncertaintyCapTime must be >= 0";
        if (!nonNegative(uncertaintyInflation))
            return "uncertaintyInflation must be >= 0";
        if (!usable(carManeuvers))
            return "carManeuvers: yawRate, accel and horizon must be finite and >= 0";
        if (!usable(pedestrianManeuvers))
            return "pedestrianManeuvers: yawRate, accel and horizon must be finite and >= 0";
        if (!nonNegative(replanTimer))
            return "replanTimer must be >= 0";
        if (!positive(initialPlanTime) || !positive(replanPlanTime) || !positive(standingPlanTime))
            return "initialPlanTime, replanPlanTime and standingPlanTime must be positive";
        if (!nonNegative(stoppedInflation) || !nonNegative(stoppedDriveOffClearance))
            return "stoppedInflation and stoppedDriveOffClearance must be >= 0";
        if (!(tracker.standingReleaseSpeed >= tracker.standingSpeed))
            return "tracker.standingReleaseSpeed must be >= tracker.standingSpeed";
        try
        {
            tracker.validate();
        }
        catch (const std::invalid_argument &e)
        {
            return e.what();
        }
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
        if (!(standingReplanShare > 0.0 && standingReplanShare <= 1.0))
            return "standingReplanShare must be in (0, 1]";
        if (!nonNegative(standingUrgentTime) || !nonNegative(standingGrace) || !nonNegative(standingReleaseDistance))
            return "standingUrgentTime, standingGrace and standingReleaseDistance must be >= 0";
        if (standingUrgentReplans < 0)
            return "standingUrgentReplans must be >= 0";
        if (!nonNegative(escapeGain) || !(escapeContactGain >= 0.0) || !(reversingEscapeContactGain >= 0.0))
            return "escapeGain, escapeContactGain and reversingEscapeContactGain must be >= 0";
        if (!(pedestrianPassingSpeed > 0.0) || !nonNegative(pedestrianPassingDistance))
            return "pedestrianPassingSpeed must be positive (infinite: off), pedestrianPassingDistance >= 0";
        if (!(improvementShare >= 0.0 && improvementShare < 1.0))
            return "improvementShare must be in [0, 1)";
        if (!isObjectiveName(objective))
            return "objective must be one of " + objectiveNameList() + ", got \"" + objective + "\"";
        if (!positive(creepDistance))
            return "creepDistance must be positive";
        if (!nonNegative(startupDelay))
            return "startupDelay must be >= 0";
        return {};
    }
} // namespace lastmile::replanning
