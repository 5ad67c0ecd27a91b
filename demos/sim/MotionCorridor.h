#pragma once

// The replanning library's motion corridor under the names the demos' commands use.
#include "lastmile/replanning/MotionCorridor.h"

namespace lastmile::sim
{
    using replanning::CarState;
    using replanning::CorridorParams;
    using replanning::motionCorridor;
} // namespace lastmile::sim
