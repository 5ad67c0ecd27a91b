#pragma once

#include <vector>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/Pose2.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/StaticObstacles.h"
#include "lastmile/replanning/PlannedMotion.h"
#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::replanning
{
    /** \brief Which part of a moving track's predicted sweep becomes static for a path replan. */
    struct CorridorParams
    {
        /** Look-ahead of the predictions swept, s. */
        double horizon{20.0};
        /** The ego is assumed to reach a place no later than at this mean speed (plus the slack), m/s. */
        double slowSpeed{1.0};
        /** Added on both sides of the ego's arrival window, s. */
        double slack{1.0};
        /** Extra growth of each footprint beyond the timing's own covering-circle reach, m. */
        double margin{0.1};
        /** Multiplies the predictions' uncertainty radius in the growth (1; 0 for the light corridor
            a replan falls back to when the full one left no path). */
        double uncertaintyScale{1.0};
    };

    /** \brief Appends \e shape at \e pose grown by \e grow on every side (a disk or a box polygon), a box
        also by \e growEnds at each end of its length. */
    void appendFootprintObstacle(std::vector<StaticObstacle> &out, const ObstacleShape &shape, const Pose2 &pose,
                                 double grow, double growEnds = 0.0);

    /**
     * \brief The predicted swept corridor of moving obstacles, as static obstacles for one path replan.
     *
     * Each prediction's footprint is sampled from \e car.t over \e params.horizon, close enough that
     * consecutive footprints overlap. A sample is grown so that a path clear of it is also clear in the
     * timing's model (uncertainty radius at that time plus the covering circles' overhang of both
     * shapes, plus the margin). It is kept only where the ego can meet it: its time lies in the ego's
     * arrival window at that distance, from full acceleration (minus the slack) to \e params.slowSpeed
     * (plus the slack); and it never covers the ego's current footprint or the goal footprint, so the
     * replan problem keeps a valid start and goal.
     */
    std::vector<StaticObstacle> motionCorridor(const timing::ObstacleList &moving, const CarState &car,
                                               const Scenario &scenario, const CorridorParams &params);

    /** \brief Time to cover \e distance from speed \e v0 accelerating at \e accel up to \e vmax, s. */
    double earliestArrival(double distance, double v0, double accel, double vmax);
} // namespace lastmile::replanning
