#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/PathNode.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/core/VehicleParams.h"
#include "lastmile/timing/LayeredIntervalSearch.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/PathGeometry.h"
#include "lastmile/timing/SafeIntervalCalculator.h"
#include "lastmile/timing/TimingOptimizer.h"
#include "lastmile/timing/TimingProblemData.h"
#include "lastmile/timing/TimingResult.h"

namespace lastmile::timing
{
    /** \brief Standstill at a cusp, s (TimingOptions::cuspDwell): long enough to change gear. */
    constexpr double DEFAULT_CUSP_DWELL = 0.5;

    /** \brief The start state of the timing: time, speed and (informational) acceleration. */
    struct StartMotion
    {
        double time{0.0}; ///< s
        /** m/s, >= 0, along the first segment's direction (backwards when it is reversed), at most its limit. */
        double speed{0.0};
        double acceleration{0.0}; ///< m/s^2; only checked against the limit (acceleration may jump at nodes)
    };

    /** \brief Everything tunable about timing. */
    struct TimingOptions
    {
        double horizon{60.0};            ///< s after the start time
        double sweepInflation{0.1};      ///< m, see SafeIntervalOptions
        double curvatureBound{-1.0};     ///< 1/m for a caller geometry; < 0: the vehicle's maxCurvature
        double bisectionTolerance{1e-3}; ///< s
        IntervalSearchOptions search;
        TimingOptimizerOptions optimizer;
        bool optimize{true};                 ///< false: return the search's timing
        double accelerationWeightScale{1.0}; ///< scales the paper's w_a (see TimingProblemData)
        double sampleTimeStep{0.1};          ///< s, dense trajectory
        double sampleDistanceStep{0.1};      ///< m, dense trajectory
        /** Also fill TimingResult::nodeSafeIntervals (only the Fig. 7 picture uses them). */
        bool nodeIntervals{false};
        /** s, how long the car stands at every cusp (where it changes direction), >= 0. */
        double cuspDwell{DEFAULT_CUSP_DWELL};
    };

    /**
     * \brief Times a geometric path against predicted obstacles: safe intervals per segment, the
     * layered interval search, the Ceres optimisation, an independent verification and the dense
     * trajectory. Never returns a timing that breaks a constraint; bad input gives a status. A car
     * that starts at rest may wait at the start pose before its first segment (departureTime).
     * A path may reverse (PathNode::reverse, with VehicleParams::maxReverseSpeed > 0): the car stops
     * at every cusp for TimingOptions::cuspDwell; timestamps[k] of a cusp k is its arrival there.
     */
    class TimingPlanner
    {
    public:
        explicit TimingPlanner(const VehicleParams &vehicle, const TimingOptions &options = {});

        /**
         * \brief Time \e path. \e geometry gives the pose at any arc length between nodes (the planner's
         * exact curves); empty: nodes joined linearly.
         */
        TimingResult plan(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles,
                          const PathGeometry &geometry = {}) const;

        /**
         * \brief The problem plan() solves (safe intervals included), for callers that run the stages
         * themselves (tests, benchmarks). Returns the reason on bad input, else an empty string.
         */
        std::string buildProblem(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles,
                                 const PathGeometry &geometry, TimingProblemData &data) const;

        /** \brief The safe-interval calculator plan() uses for a start time. */
        SafeIntervalCalculator safeIntervalCalculator(double startTime) const;

        const VehicleParams &vehicle() const { return vehicle_; }
        const TimingOptions &options() const { return options_; }

    private:
        std::string validate(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles) const;
        std::string validateSolverOptions() const;
        /** \brief The curvature bound of the path between nodes: TimingOptions::curvatureBound, or the vehicle's. */
        double curvatureBound() const;
        TimingResult planChecked(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles,
                                 const PathGeometry &geometry) const;
        /** \brief Why the search found nothing from node 0: the start pose itself, or only its first segment. */
        std::string startBlockedMessage(const GeometricPath &path, const StartMotion &start,
                                        const ObstacleList &obstacles, const TimingProblemData &data) const;
        /**
         * \brief A reversing path's timing stretch by stretch (between rest nodes), each searched and
         * optimised on its own, departing from the cusp at the previous stretch's arrival plus the dwell:
         * the joint problem's start (its time pull does not reach across a stretch timed at its limits).
         * False when a stretch cannot be timed so.
         */
        bool timeStretchwise(const TimingProblemData &data, std::vector<double> &t, std::vector<double> &v) const;
        /** \brief Safe intervals of the start pose (node 0's footprint standing there) from the start time. */
        IntervalList startPoseSafeIntervals(const GeometricPath &path, const StartMotion &start,
                                            const ObstacleList &obstacles) const;

        VehicleParams vehicle_;
        std::optional<CircleFootprint> footprint_; ///< empty when the vehicle's size is invalid
        TimingOptions options_;
    };

    /**
     * \brief The dense trajectory of a timing: rows at most \e timeStep and \e distanceStep apart
     * (also while creeping), poses from \e geometry at s_0 + s(t), s measured from the first node.
     * With \e startTime < t[0] (a car that waits at the start until its departure t[0]) it begins with
     * rest rows at the first node from \e startTime (NaN, the default: from t[0]). \e v are speed
     * magnitudes; the rows' v and a are signed (negative v on reversed segments), and at a cusp k the
     * car stands from t[k] for \e cuspDwell (rest rows) before it drives the next segment.
     */
    lastmile::Trajectory sampleTrajectory(const GeometricPath &path, const PathGeometry &geometry,
                                          const std::vector<double> &t, const std::vector<double> &v,
                                          double timeStep = 0.1, double distanceStep = 0.1,
                                          double startTime = std::numeric_limits<double>::quiet_NaN(),
                                          double cuspDwell = DEFAULT_CUSP_DWELL);
} // namespace lastmile::timing
