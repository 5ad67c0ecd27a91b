#pragma once

#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    /**
     * \brief curve.endPose(), remembered per thread for recently seen curves (bit-exact match of the
     * coefficients and length), so that the planner's table curves are integrated once, not at every
     * extension, edge check and steering step that ends one.
     *
     * A direct-mapped table of CURVE_END_POSE_CACHE_SLOTS entries per thread (72 KB, set up on a thread's
     * first call: OMPL's benchmark plans each run in a new thread): a hit returns the very value
     * endPose() computed, a miss computes it and replaces the slot. An extension ends its curve at least
     * twice (the child's state, the edge check's bounds), so even a fresh table is hit.
     */
    Pose2 cachedEndPose(const CubicCurvatureCurve &curve);

    /** \brief Slots of cachedEndPose()'s table per thread (a power of two). */
    constexpr std::size_t CURVE_END_POSE_CACHE_SLOTS = 1024;
} // namespace lastmile
