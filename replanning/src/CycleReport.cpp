#include "lastmile/replanning/CycleReport.h"

namespace lastmile::replanning
{
    const char *toString(CycleOutcome outcome)
    {
        switch (outcome)
        {
        case CycleOutcome::Timed:
            return "timed";
        case CycleOutcome::Kept:
            return "kept";
        case CycleOutcome::Braking:
            return "braking";
        case CycleOutcome::Replanned:
            return "replanned";
        case CycleOutcome::Warmup:
            return "warmup";
        case CycleOutcome::Escaping:
            return "escaping";
        }
        return "?";
    }
} // namespace lastmile::replanning
