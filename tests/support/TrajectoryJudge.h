#pragma once

// An independent judge of a written trajectory (the CSV rows t,x,y,theta,kappa,s,v,a) against its
// scenario: exact footprint collisions with the static and the scripted moving obstacles, the bounds,
// the motion limits, continuity between rows, the start and the goal. It uses exact 2-D geometry of
// its own (no production collision code, no covering circles) and its own interpolation of the
// obstacles' scripts, so that a bug in those cannot hide in the verdict.

#include <string>
#include <vector>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/PathNode.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/Trajectory.h"

namespace lastmile::test
{
    /** \brief What the judge checks and how strictly. */
    struct JudgeOptions
    {
        /** Relative excess over a limit (speed, acceleration, curvature, curvature rate) taken as rounding. */
        double limitTolerance{1e-9};
        /**
         * Absolute slack for rounding in the continuity checks, m and rad. The checks themselves are bounds
         * that every curve of arc length ds between two rows with |kappa| <= kmax and |dkappa/ds| <= R
         * keeps: the chord is at most ds and at least ds (1 - (kmax ds)^2 / 2); it leaves the mean heading
         * sideways by at most min(1.5 kmax ds^2, R ds^3 / 12); the heading change is the mean curvature
         * times ds within R ds^2 / 4 (the last two need a bounded R). A teleport or heading jump of a
         * millimetre or a milliradian at rows 0.1 m apart breaks them. 1e-8: the curves' own accuracy (the
         * solver's end tolerance), which shows where a car stands at a cusp between two stretches.
         */
        double roundingTolerance{1e-8};
        /** Rows at most this far apart (the format: 0.1 s and 0.1 m). */
        double maxRowTimeStep{0.1};
        double maxRowDistanceStep{0.1};
        /**
         * Collision proof resolution, m: an interval between two poses is proven free when the clearances
         * at its ends exceed the farthest any footprint point and obstacle point can move in it; otherwise
         * it is halved, down to intervals in which nothing moves more than this (then its end poses decide).
         */
        double proofResolution{1e-6};
        /** Check the pose continuity (off for paths whose nodes are joined by chords, not by their curves). */
        bool checkContinuity{true};
        /** Check the first row against the scenario's start (pose, curvature, speed) at time startTime. */
        bool checkStart{true};
        double startTime{0.0};
        /** Check that the last row is at rest in the goal region. */
        bool checkGoal{true};
    };

    /**
     * \brief The first violation of \e trajectory in \e scenario, or an empty string when it passes.
     *
     * Between two rows the judged motion is the rows' linear interpolation in time (position, and heading
     * the short way); every moving obstacle follows its waypoints linearly (standing before the first and
     * after the last). The footprint is the exact length x width rectangle centred on (x, y) turned by
     * theta; obstacles are closed sets (touching is a collision), the bounds a closed box the whole
     * rectangle must stay in. Collision-free is proven interval by interval (JudgeOptions::proofResolution),
     * not sampled.
     */
    std::string firstTrajectoryViolation(const Scenario &scenario, const Trajectory &trajectory,
                                         const JudgeOptions &options = {});

    /**
     * \brief The smallest exact clearance of the footprint at the rows (the minimum over rows of the distance
     * to the nearest obstacle, static or moving at the row's time; 0 when touching or overlapping). For
     * reports and for controls that place an obstacle at a known distance.
     */
    double minimumRowClearance(const Scenario &scenario, const Trajectory &trajectory);

    /**
     * \brief The scenario to judge a timed \e path in: \e vehicle, the path's first node (its curvature)
     * at \e startSpeed as the start, its last node as the goal (1 mm, 1 mrad: a timing ends exactly
     * there), the \e moving obstacles, bounds a kilometre out.
     */
    Scenario scenarioForPath(const GeometricPath &path, const VehicleParams &vehicle, double startSpeed,
                             const std::vector<MovingObstacle> &moving = {});

    /**
     * \brief A control for the judge: \e scenario plus a 5 cm disk 1 cm into the car's front-left corner at
     * row \e row, a static one, or (\e moving) one that is there only at the row's time (a kilometre away
     * a second before and after). The judge must find it on any trajectory through that row.
     */
    Scenario withCornerProbe(const Scenario &scenario, const TrajectorySample &row, bool moving);

    /**
     * \brief The moving obstacles of a closed-loop run folder's obstacles.csv ("t,id,x,y,theta", every
     * obstacle at every step), as waypoint scripts with the shapes of \e scenario's obstacles of the same
     * id: so that a driven trace.csv can be judged against where the obstacles really were.
     * \throws std::runtime_error naming the file and line for a bad row or an unknown id
     */
    std::vector<MovingObstacle> movingObstaclesFromCsv(const std::string &path, const Scenario &scenario);
} // namespace lastmile::test
