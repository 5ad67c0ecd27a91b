#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "lastmile/core/Pose2.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/replanning/CycleReport.h"
#include "lastmile/replanning/PathPlanner.h"
#include "lastmile/replanning/PlannedMotion.h"
#include "lastmile/replanning/ReplanningConfig.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/tracking/Detection.h"
#include "lastmile/timing/tracking/MultiTargetTracker.h"

namespace lastmile::replanning
{
    /** \brief The robot's state from localisation at one instant. */
    struct EgoState
    {
        double t{0.0}; ///< s, on the clock of the detections
        Pose2 pose;
        double kappa{0.0}; ///< curvature, 1/m
        double v{0.0};     ///< signed speed, m/s: negative while reversing
        double a{0.0};     ///< signed acceleration dv/dt, m/s^2
    };

    /**
     * \brief The 10 Hz replanning loop (the paper's Fig. 3): tracking, timing of the remaining path
     * from the robot's current state, the replan timer and the emergency stop.
     *
     * Each cycle(): the tracker takes the cycle's detection scans; its predictions (uncertainty capped
     * and inflated, CappedPrediction) are the obstacles the REMAINING path is timed against, from the
     * robot's current speed (TimingPlanner). If that fails, the last trajectory is kept when it is still
     * clear of the predictions, else the robot brakes at max_accel along the path; a timer starts, and
     * when it runs out the path is replanned from the robot's pose and curvature (the PathPlanner) with
     * the stopped tracks as static obstacles. The loop assumes the robot executes trajectory(): its arc
     * length along the path at ego.t is taken from there, everything else from the EgoState.
     *
     * Threading: a loop is not thread-safe: call initialize() and cycle() from one thread (different
     * loops may run on different threads at once). A replan runs on a background thread the loop
     * starts (std::async) between two cycle() calls; it works on copies (the problem, the seed, the
     * planner object) and shares nothing with the caller's thread, which collects its result in the
     * first cycle() at or after its due time (launch time plus its budget, rounded up to whole cycles),
     * waiting for it there if it is still running. At most one replan runs per loop, and the planner is
     * never called twice at once by one loop. The destructor waits for a running replan.
     */
    class ReplanningLoop
    {
    public:
        /**
         * \brief A loop on \e map: its bounds, vehicle, start, goal and static obstacles (moving obstacles,
         * sensing and the time limit are not used: the loop sees the moving world only through the
         * detections). \e seed makes the planner seeds; \e planner plans every path.
         * \throws std::invalid_argument for a bad config (ReplanningConfig::validate())
         */
        ReplanningLoop(Scenario map, const ReplanningConfig &config, std::uint64_t seed,
                       PathPlanner planner = curveBiRRTPlanner());
        ~ReplanningLoop();
        ReplanningLoop(const ReplanningLoop &) = delete;
        ReplanningLoop &operator=(const ReplanningLoop &) = delete;

        /** \brief Plan the first path from map.start and (moving) its obstacle-free timing. False when none
            was found: initialFailure() says why, and cycle() must not be called. */
        bool initialize();

        /**
         * \brief One cycle at time ego.t with the detection scans taken since the last cycle (in time
         * order, none older than the last cycle's). Afterwards trajectory() is what the robot executes
         * from ego.t on. \throws std::invalid_argument for a bad scan (MultiTargetTracker::processScan())
         */
        CycleReport cycle(const EgoState &ego, const std::vector<timing::DetectionScan> &scans);

        /** \brief The trajectory to execute now: path and timing; the robot stands after its end. */
        const PlannedMotion &trajectory() const { return motion_; }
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
        const ReplanningConfig &config() const { return config_; }

    private:
        struct ReplanResult
        {
            bool found{false};
            std::vector<CurveSegment> segments;
            double ms{0.0};    ///< wall time
            double cpuMs{0.0}; ///< CPU time of the planning thread
            /** A path by way of a refuge: the arc length of the refuge, where the car is to stop (HUGE_VAL: none). */
            double refugeS{HUGE_VAL};
        };

        /**
         * The states of one cycle (the paper's Fig. 3), in the order a cycle passes them:
         *
         *   Tracking ─┬─ warm-up ──────────────> WarmingUp ─────────────────────────────────> Done
         *             └─> CheckingDriveOff ─> AddingPhantom ─> Timing ─┬─ timed ─────> CollectingReplan
         *                                                              └─ not timed ─> AssessingStop ─┘
         *   CollectingReplan ─┬─ a replan is due ─> AdoptingReplan ─┬─ adopted ─> Done
         *                     │                                     └─ rejected (timer restarts) ─┐
         *                     └─────────────────────────────────────────────────────────> Scheduling
         *   Scheduling (timer, corridor, escape: launch?) ─> ChoosingFallback ─> Driving | Keeping |
         *   BackingOut | ContinuingEscape | Braking ─┬─ launch and none running ─> LaunchingReplan ─> Done
         *                                            └─────────────────────────────────────────> Done
         */
        enum class CycleState
        {
            Tracking,         ///< the scans update the tracks; their capped predictions are the obstacles
            WarmingUp,        ///< at rest at the start before startupDelay: stand
            CheckingDriveOff, ///< once: the first path planned again if it runs into a track's corridor
            AddingPhantom,    ///< with occlusion: a phantom car out of the unseen part of the path
            Timing,           ///< the remaining path timed from the current state (creeping past a phantom)
            AssessingStop,    ///< no safe timing: is braking to a stop clear of the moving tracks?
            CollectingReplan, ///< is a background replan due?
            AdoptingReplan,   ///< the collected replan, adopted if it joins and is safe (or escapes)
            Scheduling,       ///< launch a replan? (timer ran out, the path enters a corridor, escape)
            ChoosingFallback, ///< which motion without a new path
            Driving,          ///< outcome Timed: the new timing of the remaining path
            Keeping,          ///< outcome Kept: the last trajectory is still clear
            BackingOut,       ///< outcome Escaping: reversing allowed, backing along the path it came is clearer
            ContinuingEscape, ///< outcome Escaping: braking would stop inside a track's sweep
            Braking,          ///< outcome Braking: to a stop along the path
            LaunchingReplan,  ///< a replan starts in the background
            Done,
        };

        /** What a back-out is made of: the path it leaves, where it stops on it and how far back it may go. */
        struct BackOutBase
        {
            std::vector<CurveSegment> segments; ///< the path driven forward before backing out
            double pivot{HUGE_VAL};             ///< arc length of the stop where the car starts backing
            double from{HUGE_VAL};              ///< the farthest back it may go (a cusp, the start or MAX_BACK_OUT)
        };

        /** Why a replan is launched. */
        enum class LaunchCause
        {
            None,
            Timer,    ///< timing kept failing for replanTimer
            Corridor, ///< the path runs into a moving track's predicted corridor
            Escape,   ///< standing is not clear: a way out is needed now
        };

        /** How a motion meets the moving tracks' predictions, what escapes are compared by. */
        struct PredictedContact
        {
            double time{HUGE_VAL};      ///< of the first contact with a track's body, s (HUGE_VAL: none)
            double clearance{HUGE_VAL}; ///< least predicted clearance (uncertainty included), m

            bool contact() const { return time < HUGE_VAL; }
            /** Adds the sample at \e tau: \e withUncertainty the clearance, \e fromBodies without uncertainty. */
            void add(double tau, double withUncertainty, double fromBodies)
            {
                clearance = std::min(clearance, withUncertainty);
                if (!contact() && fromBodies <= 0.0)
                    time = tau;
            }
        };

        /** Everything one cycle works on, from state to state. */
        struct CycleContext
        {
            CycleContext(const EgoState &ego, double pathS, const std::vector<timing::DetectionScan> &scans);

            const std::vector<timing::DetectionScan> &scans;
            CarState car;       ///< the ego state, with its arc length on the trajectory
            CycleReport report; ///< what the cycle returns
            std::chrono::steady_clock::time_point
                start;          ///< for planningMs (moved on by waits that are not the cycle's)
            PlannedMotion next; ///< the new timing of the remaining path (or a back-out), if any
            bool timed{false};
            bool crept{false};                    ///< the timing is a creep past an occlusion phantom
            PlannedMotion brake;                  ///< braking to a stop along the path (no safe timing)
            timing::ObstacleList threats;         ///< the moving tracks (no safe timing)
            PredictedContact brakeContact;        ///< of braking, from threats
            PredictedContact keepContact;         ///< of the last trajectory (escaping)
            bool escaping{false};                 ///< no safe timing, and braking is not clear either
            BackOutBase backOut;                  ///< what the back-out in next is made of
            std::vector<StaticObstacle> corridor; ///< of the moving tracks, for a replan
            LaunchCause launch{LaunchCause::None};
        };

        /** One transition: does the state's work and returns the next state. */
        CycleState step(CycleState state, CycleContext &c);
        CycleState track(CycleContext &c);
        CycleState warmUp(CycleContext &c);
        CycleState checkDriveOff(CycleContext &c);
        CycleState addPhantom(CycleContext &c);
        CycleState timeRemainingPath(CycleContext &c);
        CycleState assessStop(CycleContext &c);
        CycleState collectReplan(CycleContext &c);
        CycleState adoptReplan(CycleContext &c);
        CycleState schedule(CycleContext &c);
        CycleState chooseFallback(CycleContext &c);
        CycleState drive(CycleContext &c);
        CycleState keep(CycleContext &c);
        CycleState continueEscape(CycleContext &c);
        CycleState backAway(CycleContext &c);
        CycleState brake(CycleContext &c);
        CycleState launch(CycleContext &c);
        /** After drive(), keep(), continueEscape() or brake(): LaunchingReplan when one is to start (and
            standing does not hold it back). */
        CycleState launchOrDone(CycleContext &c) const;
        /** The budget of a replan launched from the standing pose: escapePlanTime when escaping. */
        double standingPlanBudget(const CycleContext &c) const;
        /** The current motion keeps the car standing from \e t for \e duration. */
        bool keepsStanding(double t, double duration) const;
        /** Begins a wait when the car stands (its EgoState speed is 0) and none runs; ends it once the
            car is standingReleaseDistance from where it began. */
        void recordWait(const EgoState &ego);
        /** The car waits: it stood at this cycle's start or has crept less than standingReleaseDistance
            since it last stood. */
        bool waits() const { return wait_.since != HUGE_VAL; }
        /** The car waits, and a replan now would exceed standingReplanShare: it waits, unless it is an
            escape from a track predicted to reach the car within standingUrgentTime (standingUrgentReplans
            per wait). */
        bool standingThrottled(const CycleContext &c) const;
        /** The car waits, past its standingGrace, and standingReplanShare holds the next replan back. */
        bool shareSpent(double t) const;

        /** With reversing: a back-out along the forward stretch behind the car (then forward again and on),
            or a longer one of the back-out under way, into c.next when it is clearer() than braking
            and keeping. */
        bool backOut(CycleContext &c) const;
        /** The longest back-out from \e base at least \e minBack long whose predicted contact with c.threats
            (over its whole motion) is clearer() than standingContact(c), into c.next and c.backOut. */
        bool longestClearBackOut(const BackOutBase &base, double minBack, CycleContext &c) const;
        /** A creep of creepDistance along the path, when it and the stop after it are safe. */
        bool creepPastPhantom(CycleContext &c);
        /** The collected replan \e r's motion from the car in \e out, or why none: empty when it is not taken. */
        std::string adoption(const ReplanResult &r, const CycleContext &c, PlannedMotion &out, bool &escape) const;
        void recordFailedReplan(const CycleContext &c);
        /** The drive-off check's replacement of the first path, planned around the corridor (full, then light). */
        bool planAroundCorridor(const CarState &car, std::vector<CurveSegment> &segments);

        /** A confirmed track's prediction as the loop uses it: constant velocity, capped and inflated
            (CappedPrediction, a standing one's radius at most its held reach), grown by the manoeuvre
            envelope of its kind while it moves. */
        std::shared_ptr<const timing::ObstaclePrediction> trackPrediction(const timing::Track &track) const;
        /** Holds the reach of every standing track whose grown radius has come over \e car's body (it
            stopped beside the car, or its radius grew over it) short of the car, so that the car may leave,
            while the track stands: timed motions, and paths round the track, come no closer. */
        void holdStandingReaches(const CarState &car);
        timing::ObstacleList cappedPredictions() const;
        /** Speed limits past the pedestrian tracks (ReplanningConfig::pedestrianPassingSpeed) on the nodes of
            \e path, the rest of \e segments from the car on, which leaves its first node at \e startSpeed. */
        void limitSpeedPastPedestrians(const std::vector<CurveSegment> &segments, GeometricPath &path,
                                       double startSpeed) const;
        /** Times the rest of \e segments from \e car (its state as the first node, then the later junctions). */
        bool timeRemaining(const std::vector<CurveSegment> &segments, const CarState &car, PlannedMotion &out,
                           double untilS = HUGE_VAL, bool obstacleFree = false) const;
        /** Minimum predicted clearance of \e motion's keep fallback (the car's covering circles vs
            \e obstacles' circles grown by their uncertainty and half a sample of travel) from \e t over
            the timing horizon; the scan stops once it is <= \e stopBelow. The motion is followed for
            keepHorizon, or up to \e followUntil when that is later (an escape, followed to its stop); the
            scan ends at \e scanUntil when that comes before the horizon. */
        double predictedClearance(const PlannedMotion &motion, double t, const timing::ObstacleList &obstacles,
                                  double stopBelow = -HUGE_VAL, double followUntil = -HUGE_VAL,
                                  double scanUntil = HUGE_VAL) const
        {
            return scanFallback(motion, t, obstacles, stopBelow, followUntil, scanUntil, false).clearance;
        }
        /** predictedClearance()'s scan; with \e findContact also the first contact with a track's body. */
        PredictedContact scanFallback(const PlannedMotion &motion, double t, const timing::ObstacleList &obstacles,
                                      double stopBelow, double followUntil, double scanUntil, bool findContact) const;
        /** What escapes are compared by: \e motion's first contact with \e threats' bodies (when
            contactGain() is finite: else none) and its least predicted clearance from them (followed to
            \e followUntil) over the timing horizon. */
        PredictedContact predictedContact(const PlannedMotion &motion, double t, const timing::ObstacleList &threats,
                                          double followUntil = -HUGE_VAL) const
        {
            return scanFallback(motion, t, threats, -HUGE_VAL, followUntil, HUGE_VAL, std::isfinite(contactGain()));
        }
        /** The escapes' contact gain for this vehicle: reversingEscapeContactGain when it may reverse,
            else escapeContactGain. */
        double contactGain() const
        {
            return map_.vehicle.maxReverseSpeed > 0.0 ? config_.reversingEscapeContactGain : config_.escapeContactGain;
        }
        /** \e a is clearer than \e b: its first contact comes contactGain() later, or about as late and
            its least clearance is \e clearanceGain larger. */
        bool clearerBy(const PredictedContact &a, const PredictedContact &b, double clearanceGain) const;
        /** clearerBy() escapeGain: an escape that is clearer than standing. */
        bool clearer(const PredictedContact &a, const PredictedContact &b) const
        {
            return clearerBy(a, b, config_.escapeGain);
        }
        /** The better of braking and keeping in \e c: what an escape must be clearer() than. */
        const PredictedContact &standingContact(const CycleContext &c) const
        {
            return clearerBy(c.keepContact, c.brakeContact, 0.0) ? c.keepContact : c.brakeContact;
        }
        bool motionClear(const PlannedMotion &motion, double t) const
        {
            return predictedClearance(motion, t, predictions_, 0.0) > 0.0;
        }
        /** \e motion followed for the next keepHorizon (no stop after it) is clear of every prediction. */
        bool nearTermClear(const PlannedMotion &motion, double t) const
        {
            const double until = t + config_.keepHorizon;
            return predictedClearance(motion, t, predictions_, 0.0, until, until) > 0.0;
        }
        /** A back-out was taken on the current path and its stop is still ahead of \e car. */
        bool backingOut(const CarState &car) const { return backOutStopS_ > car.pathS + 1e-6; }
        /** The best escape along \e segments from \e start (timed without obstacles to one of a few stop
            distances), if its predicted contact with \e threats is clearer() than \e baseline. */
        bool bestEscape(const std::vector<CurveSegment> &segments, const CarState &start,
                        const timing::ObstacleList &threats, const PredictedContact &baseline,
                        PlannedMotion &out) const;
        /** The refuge for an escape from \e from (escapeRefuges): of a few poses beside the car's way, statically
            free in \e problem with a margin, the one where standing from the earliest arrival to the timing
            horizon is predicted clearest of \e threats, if that is clearer() than \e baseline. */
        std::optional<Pose2> bestRefuge(const CarState &from, const Scenario &problem,
                                        const timing::ObstacleList &threats, const PredictedContact &baseline) const;
        /** The collected refuge path \e r's motion from \e start to its stop at the refuge, when timed clear or,
            escaping, clearer than braking and keeping; empty when it is not taken. */
        std::string refugeAdoption(const ReplanResult &r, const CycleContext &c, const CarState &start,
                                   PlannedMotion &out) const;
        /** Confirmed moving tracks at least corridorTrackAge old, as capped predictions. */
        timing::ObstacleList movingTracks() const;
        bool pathEntersCorridor(const std::vector<CurveSegment> &segments, double fromS,
                                const std::vector<StaticObstacle> &corridor) const;
        /** How much a replan grows a standing track's static stand-in, m: at least stoppedInflation, and
            as far as the timing's prediction of it reaches, so a path round it can also be timed. */
        double standingGrowth(const timing::Track &track) const;
        /** The replan problem from \e from: stopped tracks and \e corridor as static obstacles. */
        Scenario replanProblem(const CarState &from, const std::vector<StaticObstacle> &corridor) const;
        /** A path from \e from around \e corridor within \e timeLimit, on this thread. */
        bool planPath(const CarState &from, const std::vector<StaticObstacle> &corridor, double timeLimit,
                      std::vector<CurveSegment> &segments);
        /** Starts planning \e problem (replanProblem() from \e from) in the background; collected by a later cycle.
            With a \e refuge: a path to it in half the budget, then on from where that path ends to the goal in
            the rest, joined. */
        void launchReplan(const CarState &from, const Scenario &problem, double t, double limit,
                          const std::optional<Pose2> &refuge = std::nullopt);
        /** \e plan's result with the wall and planning-thread CPU time it took. */
        static ReplanResult timedReplan(const std::function<ReplanResult()> &plan);
        /** \e planner's path for \e request. */
        static ReplanResult directPath(const PathPlanner &planner, const PathRequest &request);
        /** A path to the refuge (\e toRefuge), then \e onward from where it ends, joined; not found unless both are. */
        static ReplanResult refugePath(const PathPlanner &planner, const PathRequest &toRefuge, PathRequest onward);
        unsigned int nextPlannerSeed();
        /** The request for \e problem within \e timeLimit: the next seed and the config's path quality. */
        PathRequest pathRequest(Scenario problem, double timeLimit);

        Scenario map_;
        ReplanningConfig config_;
        std::uint64_t seed_;
        PathPlanner planner_;
        timing::TimingPlanner timer_;
        timing::MultiTargetTracker tracker_;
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
        double pendingDue_{0.0};               ///< the cycle time from which the pending replan is collected
        int failedReplans_{0};                 ///< since the last adopted replan
        double nextStandingLaunch_{-HUGE_VAL}; ///< no replan while the car waits before this time
        int escapeLaunches_{0};                ///< escape replans launched (every other one via a refuge)
        /** The current wait: when and where the car stopped (since HUGE_VAL: none). */
        struct Wait
        {
            double since{HUGE_VAL};
            Pose2 pose;
            int urgentReplans{0}; ///< escapes launched past standingReplanShare (standingUrgentTime)
        } wait_;
        /** The back-out taken on the current path (its pivot HUGE_VAL: none) and the arc length of its stop. */
        BackOutBase backOut_;
        double backOutStopS_{-HUGE_VAL};
        /** With reversing: the last MAX_BACK_OUT metres driven on earlier paths, up to the current path's start. */
        std::vector<CurveSegment> trail_;
        /** Standing tracks' held reaches (holdStandingReaches()), m, by track id. */
        std::map<int, double> standingReach_;
    };
} // namespace lastmile::replanning
