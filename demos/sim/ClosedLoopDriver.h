#pragma once

#include <cmath>
#include <cstdint>
#include <future>
#include <string>
#include <vector>

#include <ompl/base/PlannerStatus.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/tracking/Detection.h"
#include "lastmile/timing/tracking/Detector.h"
#include "lastmile/timing/tracking/MultiTargetTracker.h"
#include "sim/ClosedLoopConfig.h"
#include "sim/PlannedMotion.h"

namespace lastmile::sim
{
    /** \brief What one cycle decided. */
    enum class CycleOutcome
    {
        Timed,     ///< the remaining path was re-timed safely
        Kept,      ///< timing failed; the last trajectory is still clear of the predictions and is kept
        Braking,   ///< timing failed and the last trajectory is not clear: braking to a stop along the path
        Replanned, ///< the replan timer ran out: a new path from the current state, timed safely
        Warmup,    ///< standing at the start while the tracker confirms its first tracks
        Escaping,  ///< no safe timing and standing is not clear either: the motion with the largest predicted clearance
    };

    /** \brief "timed", "kept", "braking", "replanned", "warmup", "escaping". */
    const char *toString(CycleOutcome outcome);

    /** \brief The record of one cycle. */
    struct CycleRecord
    {
        double t{0.0};
        CycleOutcome outcome{CycleOutcome::Timed};
        double planningMs{0.0};      ///< wall time of the cycle's tracking, timing and replanning
        int tracks{0};               ///< confirmed tracks
        bool replanAttempted{false}; ///< a path replan was launched (it runs until the next cycle)
        bool phantom{false};         ///< an occlusion phantom was among the predictions (occlusion only)
        double replanMs{0.0};        ///< wall time of the background replan collected in this cycle
        bool escape{false};          ///< an escape replan (not provably clear, but clearer than standing) was adopted
    };

    /**
     * \brief The 10 Hz replanning loop (the paper's Fig. 3): tracking, timing of the remaining path
     * from the car's current state, the replan timer and the emergency stop.
     *
     * Each cycle(): the tracker takes the cycle's detection scans; its predictions (uncertainty capped
     * and inflated, CappedPrediction) are the obstacles the REMAINING path is timed against, from the
     * car's current speed (TimingPlanner). If that fails, the last trajectory is kept when it is still
     * clear of the predictions, else the car brakes at max_accel along the path; a timer starts, and
     * when it runs out the path is replanned from the car's pose and curvature (CurveBiRRT) with the
     * stopped tracks as static obstacles. The car is assumed to execute motion() exactly.
     */
    class ClosedLoopDriver
    {
    public:
        /** \throws std::invalid_argument for a bad config */
        ClosedLoopDriver(Scenario scenario, const ClosedLoopConfig &config, std::uint64_t seed);

        /** \brief Plan the first path and its obstacle-free timing. False when no path was found. */
        bool initialize();

        /** \brief One cycle at time \e t; \e car is where motion() puts the car at \e t. */
        CycleRecord cycle(double t, const CarState &car, const std::vector<timing::DetectionScan> &scans);

        /** \brief What the car executes now. */
        const PlannedMotion &motion() const { return motion_; }
        /** \brief Paths planned so far, the first included. */
        const std::vector<std::vector<CurveSegment>> &paths() const { return paths_; }
        int replans() const { return static_cast<int>(paths_.size()) - 1; }
        double initialPlanningMs() const { return initialPlanningMs_; }
        /**
         * \brief Why initialize() returned false: "invalid_start" (start in collision, out of bounds or
         * |kappa| > kmax), "invalid_goal", "timeout" (no path within initialPlanTime), "no_safe_timing"
         * (a path, but a moving start cannot be timed on it) or "no_path" (the planning problem could not
         * be set up); empty after a success.
         */
        const std::string &initialFailure() const { return initialFailure_; }
        const timing::MultiTargetTracker &tracker() const { return tracker_; }
        /** \brief The predictions used by the last cycle. */
        const timing::ObstacleList &predictions() const { return predictions_; }

    private:
        timing::ObstacleList cappedPredictions() const;
        /** Times the rest of \e segments from \e car (its state as the first node, then the later junctions). */
        bool timeRemaining(const std::vector<CurveSegment> &segments, const CarState &car, PlannedMotion &out,
                           double untilS = HUGE_VAL, bool obstacleFree = false) const;
        /** Minimum predicted clearance of \e motion's keep fallback (the car's covering circles vs
            \e obstacles' circles grown by their uncertainty and half a sample of travel) from \e t over
            the timing horizon; the scan stops once it is <= \e stopBelow. */
        double predictedClearance(const PlannedMotion &motion, double t, const timing::ObstacleList &obstacles,
                                  double stopBelow = -HUGE_VAL) const;
        bool motionClear(const PlannedMotion &motion, double t) const
        {
            return predictedClearance(motion, t, predictions_, 0.0) > 0.0;
        }
        /** The best escape along \e segments from \e start (timed without obstacles to one of a few stop
            distances), if its predicted clearance from \e threats beats \e baseline by escapeGain. */
        bool bestEscape(const std::vector<CurveSegment> &segments, const CarState &start,
                        const timing::ObstacleList &threats, double baseline, PlannedMotion &out) const;
        /** Confirmed tracks faster than stoppedSpeed, as capped predictions. */
        timing::ObstacleList movingTracks() const;
        bool pathEntersCorridor(const std::vector<CurveSegment> &segments, double fromS,
                                const std::vector<StaticObstacle> &corridor) const;
        /** The replan problem from \e from: stopped tracks and \e corridor as static obstacles. */
        Scenario replanProblem(const CarState &from, const std::vector<StaticObstacle> &corridor) const;
        /** Starts planning from \e from in the background; collected by the next cycle. */
        void launchReplan(const CarState &from, const std::vector<StaticObstacle> &corridor, double t, double limit);
        /** CurveBiRRT within \e timeLimit of CPU time; with \e shortcut its path is shortened in what is left.
            \e status (if given) gets the planner's status (ABORT when the problem could not be set up). */
        static bool planPath(const Scenario &problem, double timeLimit, unsigned int seed, bool shortcut,
                             std::vector<CurveSegment> &segments, ompl::base::PlannerStatus *status = nullptr);
        unsigned int nextPlannerSeed();

        struct ReplanResult
        {
            bool found{false};
            std::vector<CurveSegment> segments;
            double ms{0.0};
        };

        Scenario scenario_;
        ClosedLoopConfig config_;
        std::uint64_t seed_;
        timing::TimingPlanner timer_;
        timing::MultiTargetTracker tracker_;
        timing::Detector visibility_; ///< no obstacles: its occlusion test only
        timing::ObstacleList predictions_;
        PlannedMotion motion_;
        std::vector<std::vector<CurveSegment>> paths_;
        double failingSince_{-1.0}; ///< < 0: timing did not fail in the last cycle
        double initialPlanningMs_{0.0};
        std::string initialFailure_;
        int planAttempts_{0};
        double nextCorridorAttempt_{0.0};   ///< no corridor-triggered replan before this time
        double corridorBackoff_{0.0};       ///< wait after the next failed attempt, s (set from the config)
        bool driveOffChecked_{false};       ///< the first path was checked against the corridor at drive-off
        std::future<ReplanResult> pending_; ///< the replan running in the background, if any
        CarState pendingStart_;
        double pendingDue_{0.0};
        int failedReplans_{
            0}; ///< since the last adopted replan ///< the cycle time from which the pending replan is collected
    };
} // namespace lastmile::sim
