#pragma once

#include <vector>

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::bench
{
    /** \brief One pose of a densely sampled path with the steering curvature there and the driving direction. */
    struct PathSample
    {
        Pose2 pose;
        double kappa{0.0}; ///< steering curvature, 1/m (left positive, also when reversing)
        int direction{1};  ///< +1 forward, -1 reverse
        double s{0.0};     ///< distance driven from the path's start (reverse pieces count positive), m
    };

    /** \brief The per-run quality figures the OMPL benchmark adds to OMPL's own columns. */
    struct PathMetrics
    {
        double length{0.0};           ///< driven length (last sample's s minus the first's), m
        double maxCurvature{0.0};     ///< max |kappa|, 1/m
        double maxCurvatureJump{0.0}; ///< max |kappa_i - kappa_{i-1}| over consecutive samples, 1/m
        double minClearance{0.0};     ///< smallest footprint clearance over the samples, m
        int cusps{0};                 ///< changes of driving direction
    };

    /**
     * \brief lastmile's edges sampled at most \e spacing apart (curvature from the cubic curves); a
     * sample's direction is that of the stretch it starts (the last sample's, of the last stretch).
     */
    std::vector<PathSample> sampleCurvePath(const std::vector<CurveSegment> &segments, double spacing);

    /**
     * \brief A path of a DubinsStateSpace sampled at most \e spacing apart: every edge re-solved with
     * dubins(), each of its arcs (radius \e turningRadius, the space's own: OMPL 1.5.2 has no getter) and straights
     * walked exactly. At a join between pieces both sides are emitted (same pose, each piece's curvature), so a
     * curvature jump shows at full height.
     */
    std::vector<PathSample> sampleDubinsPath(const ompl::base::DubinsStateSpace &space, double turningRadius,
                                             const ompl::geometric::PathGeometric &path, double spacing);

    /** \brief As sampleDubinsPath() for a ReedsSheppStateSpace (pieces may be driven in reverse). */
    std::vector<PathSample> sampleReedsSheppPath(const ompl::base::ReedsSheppStateSpace &space, double turningRadius,
                                                 const ompl::geometric::PathGeometric &path, double spacing);

    /**
     * \brief Length, curvature figures and cusps of \e samples, and the minimum of world.clearance() over
     * them. \throws std::invalid_argument for an empty sample list
     */
    PathMetrics measurePath(const std::vector<PathSample> &samples, const CollisionWorld &world);
} // namespace lastmile::bench
