#pragma once

#include <cmath>
#include <string>

#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/replanning/MotionCorridor.h"
#include "lastmile/replanning/OcclusionPhantom.h"
#include "lastmile/replanning/PathPlanner.h"
#include "lastmile/timing/ManeuverEnvelopePrediction.h"
#include "lastmile/timing/tracking/TrackerConfig.h"

namespace lastmile::replanning
{
    /** \brief The tracker defaults of the loop: TrackerConfig's, with stopped tracks predicted to stand. */
    timing::TrackerConfig replanningTrackerConfig();

    /** \brief Whether the loop smooths its replanned paths with CurvePathOptimizer: no. The optimiser's Ceres
        iterations are not counted by the loop's budgets (a work budget counts planner checks; one window's
        solve runs up to tens of ms between checks), so replans keep the improved, shortened route. */
    constexpr bool OPTIMIZE_REPLANNED_PATHS = false;

    /**
     * \brief Every setting of the replanning loop, planner, timing and tracker (docs/replanning.md),
     * with its default and why.
     */
    struct ReplanningConfig
    {
        /** Replanning cycle, s: the paper's 10 Hz. ReplanningLoop::cycle() is called this often. */
        double cycle{0.1};
        /** The timing looks this far ahead of the current time, s: long enough to wait for a car and
            still drive the rest of a 50 m path. */
        double timingHorizon{60.0};
        /** A prediction's uncertainty radius stops growing after this look-ahead, s. The tracker's growth
            law bounds the Kalman covariance up to 3 s (TrackerConfig::predictionHorizon); beyond it the
            radius would swallow the road, and the loop re-predicts every cycle anyway. */
        double uncertaintyCapTime{1.0};
        /** The same for a standing track, s: its radius grows with the velocity estimate's noise, by about
            0.75 m in a second, enough to close a lane beside a pedestrian who stands at the kerb for good.
            A standing mover that starts off is a moving track again within about a second (the
            tracker's standingReleaseSpeed), and the lag until then is what uncertaintyInflation covers. */
        double standingUncertaintyCapTime{0.3};
        /** Added to every prediction's radius, m: covers the car's motion within one cycle at low speed
            and the tracker's lag after a standing start (up to ~0.75 m for ~1 s, docs/tracking.md). */
        double uncertaintyInflation{0.3};
        /** What a moving car track (a box) may do beyond its constant-velocity line: its prediction grows
            by timing::maneuverRadius() of its observed speed (ManeuverEnvelopePrediction). A turn of up to
            0.6 rad/s (a 6 m radius at 3.6 m/s) and a speed change of 1.5 m/s^2, for the first second of
            look-ahead (the timing re-predicts every cycle; a 2 s envelope made the car slower and
            collided no less on generated traffic, docs/closed-loop.md); horizon 0 switches it off. */
        timing::ManeuverLimits carManeuvers{0.6, 1.5, 1.0};
        /** The same for a moving pedestrian track (a disk): turning round within a second, 1 m/s^2. */
        timing::ManeuverLimits pedestrianManeuvers{3.0, 1.0, 1.0};
        /** When timing fails, the last motion is kept if it is clear of the predictions this far ahead,
            s, else the car brakes: at least the stopping time from max speed (3 s) plus margin. */
        double keepHorizon{5.0};
        /** A moving track adds its corridor to a replan once it is this old, s: before, its velocity
            (from a 3 m/s prior) is too uncertain to say where it goes. */
        double corridorTrackAge{1.0};
        /** After timing first fails, the path is replanned once this timer runs out, s (then again after
            each further timer length while timing keeps failing). */
        double replanTimer{2.0};
        /** Planning time of the first path, s. */
        double initialPlanTime{2.0};
        /** Planning time of a replanned path inside a cycle, s: with its timing (~10-30 ms) the cycle
            stays under 100 ms. */
        double replanPlanTime{0.08};
        /** Planning time of a replan while the car stands (and its motion keeps it standing that long),
            s: the search runs in the background over several cycles, from the standing pose. */
        double standingPlanTime{0.25};
        /** A replan while the current path still has a safe timing is adopted only if it arrives this
            much earlier, s. */
        double replanGain{1.0};
        /** A replan without a safe timing is taken this far (then a stop) when the current path has none
            either and that short motion with its stop is safe, m. */
        double partialReplanDistance{10.0};
        /** Planning time of an escape replan, s: timing fails and even standing where the car is (or
            where braking stops it) is not clear of the predictions, so a track is predicted to sweep
            that place. Such a replan is launched without the backoff, within standingReplanShare
            while the car stands. */
        double escapePlanTime{0.5};
        /** While the car waits (standingReleaseDistance), its replans take at most this share of a core:
            a replan launched while it waits, with budget B, is followed by the next one launched while it
            waits no earlier than B / standingReplanShare after it, whatever their causes (timer, corridor, escape); in
            (0, 1], 1: back to back. A standing car re-times its path every cycle all the same, so it
            drives off as soon as the way is clear. */
        double standingReplanShare{0.15};
        /** The first this many seconds of a wait replan at full rate, s: just after stopping is when a
            way out is likeliest needed or a new way opens; a long wait is what burns a core. */
        double standingGrace{2.0};
        /** A wait (the stand the grace and standingReplanShare count from) ends once the car has driven
            this far from where it began, m: shorter creeps (a car that edges forward and stops again
            while it waits) continue it; 0: any motion ends it. */
        double standingReleaseDistance{0.5};
        /** An escape replan is not held back by standingReplanShare when a moving track is predicted to
            reach the standing car within this, s (0: never), for at most standingUrgentReplans such
            replans per wait: Bypass's car on the centre line finds its way aside only as the oncoming
            car nears, and a car standing by passing traffic would otherwise plan back to back. */
        double standingUrgentTime{3.0};
        /** Escape replans per wait that standingUrgentTime lets past standingReplanShare. */
        int standingUrgentReplans{6};
        /** An escape (a motion that is not provably clear) replaces braking or standing when its least
            predicted clearance from the moving tracks over the horizon is larger by escapeGain, m. */
        double escapeGain{0.05};
        /** Opt-in (finite values): an escape also replaces braking or standing when its first predicted
            contact with a moving track's body (its shape on its predicted line, without the uncertainty
            radius) comes this much later, s, and never when it comes this much earlier; between the two
            escapeGain decides. A later contact leaves the next cycles time to get out of the way, and a
            contact 40 s ahead no longer outweighs one 15 s ahead. Off (infinite) by default: on the
            generated traffic's tuning slice 0.5 s reached 4 more goals and collided 4 times fewer while
            moving, but in Bypass (seed 3) the car then stands in the oncoming car's way where a creep
            aside that meets its body sooner, more shallowly, is the way out (docs/closed-loop.md). */
        double escapeContactGain{HUGE_VAL};
        /** escapeContactGain for a vehicle that may reverse (max_reverse_speed > 0), s. On by default:
            a car that may back away is not stuck where a later contact left it (docs/closed-loop.md). */
        double reversingEscapeContactGain{0.5};
        /** Opt-in (finite values): where the car's body comes within pedestrianPassingDistance of a
            pedestrian track (a disk) on its way, it drives at most this fast, m/s (or as slow as braking
            at 0.9 of the acceleration limit allows, where it is already closer). A pedestrian who stands
            beside the way may step out: from 3 m/s the car needs 4.5 m to stop, from 1.5 m/s 1.1 m. */
        double pedestrianPassingSpeed{HUGE_VAL};
        /** m, between the car's body and a pedestrian's, within which pedestrianPassingSpeed holds. */
        double pedestrianPassingDistance{2.0};
        /** Every other escape replan plans to a refuge instead of straight to the goal: a pose beside the
            car's way (a few metres ahead, a lane's width to either side) where standing is predicted
            clearer of the moving tracks than here, then on from it to the goal; the car is timed to stop
            there (ReplanningLoop::bestRefuge): a faster car from behind passes a car pulled aside, not one
            that stops in its lane. Off by default: on the generated traffic it changed no outcome class
            (docs/closed-loop.md). */
        bool escapeRefuges{false};
        /** A failed corridor-triggered replan is retried after this, s, then after twice as long each
            time up to replanBackoffMax (the planning runs in the background, between cycles). */
        double replanRetry{0.5};
        double replanBackoffMax{8.0};
        /** The tracker of the detections. tracker.measurementStd is the sensor's position noise.
            A confirmed track whose speed estimate falls below tracker.standingSpeed (0.3 m/s here) has
            stopped until it exceeds tracker.standingReleaseSpeed (0.6 m/s): it is treated as a static
            obstacle when replanning and predicted to stand in the timing. The hysteresis keeps a
            stopped car's noisy estimate (up to ~0.3 m/s) from flickering it back to moving. */
        timing::TrackerConfig tracker{replanningTrackerConfig()};
        /** Static stand-ins of stopped obstacles are grown by at least this, m (tracker noise plus
            margin), and as far as the timing's prediction of the track reaches (its capped uncertainty
            radius and the sweep inflation, ~1.1 m for a pedestrian): a path that passes closer could not
            be timed. Where the larger growth would cover the car or the goal, this alone. */
        double stoppedInflation{0.5};
        /** A stopped car may drive off along its length, either way (a box's reported heading is known
            only up to a half turn): its static stand-in is longer by this at each end, m, so a replan
            does not pass just in front of it. Left out where it would cover the car or the goal. */
        double stoppedDriveOffClearance{5.0};
        /** The moving tracks' predicted swept corridor added as static obstacles to a path replan
            (MotionCorridor.h); horizon 0 switches it off. */
        CorridorParams corridor;
        /** A car starting at rest waits this long for the tracker to confirm what it sees (3 hits in
            5 scans at 10 Hz), s: driving off blind could commit it to a place it cannot wait in. */
        double startupDelay{1.0};
        /** Static disks and polygons block the sensor's line of sight: what the sensor cannot see of the
            path ahead may hold a car (a phantom, below). Off by default: in Wait the passage walls
            hide the oncoming car until the ego is inside the passage, where it can no longer wait. */
        bool occlusion{false};
        /** With occlusion: the car assumed to come out of the unseen part of the path (OcclusionPhantom.h). */
        PhantomParams phantom;
        /** With a phantom and the car waiting, it creeps this far ahead (and stops) when that is safe, m:
            moving up is what lets it see past the occlusion. */
        double creepDistance{2.0};
        /** The paper's behaviour: every planned path is the planner's first, as found. Off by default:
            a path is improved (CurveBiRRT's anytime mode, by \e objective) for at most
            improvementShare of its planning budget after the first path, then shortened by
            CurvePathShortcutter in what is left; the planner call returns within the budget. A shorter,
            straighter path is faster to drive and easier to time past the moving obstacles. */
        bool firstSolution{false};
        /** The objective the improvement compares routes by (makeObjective(): "length", "smooth"). */
        std::string objective{"length"};
        /** The most of a planning budget the improvement takes after the first path, in [0, 1): a
            quarter leaves the shortcut room even when the first path comes late. The loop's own value, not
            DEFAULT_IMPROVEMENT_SHARE: the loop's improvement is one search (no restarts) under its counted
            budget, and the shortcut, its only smoothing, needs the rest. */
        double improvementShare{LOOP_IMPROVEMENT_SHARE};

        /** \brief Empty when every value is usable, else the reason naming the field. */
        std::string validate() const;
    };
} // namespace lastmile::replanning
