#include "lastmile/replanning/ReplanningLoop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <variant>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/replanning/CappedPrediction.h"
#include "lastmile/replanning/MotionCorridor.h"
#include "lastmile/replanning/OcclusionPhantom.h"
#include "lastmile/timing/ScriptedObstaclePrediction.h"

namespace lastmile::replanning
{
    namespace
    {
        /** Junctions closer than this ahead of the car are dropped: the timing needs no tiny segment. */
        constexpr double MIN_SEGMENT = 0.05;

        double millisecondsSince(std::chrono::steady_clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }

        timing::TimingOptions timingOptions(const ReplanningConfig &config)
        {
            timing::TimingOptions o;
            o.horizon = config.timingHorizon;
            return o;
        }

        /** The static part of \e scenario: what the loop knows before it sees anything. */
        Scenario staticPart(Scenario scenario)
        {
            scenario.movingObstacles.clear();
            return scenario;
        }

        const ReplanningConfig &validated(const ReplanningConfig &config)
        {
            const std::string why = config.validate();
            if (!why.empty())
                throw std::invalid_argument("replanning config: " + why);
            return config;
        }
    } // namespace

    ReplanningLoop::ReplanningLoop(Scenario map, const ReplanningConfig &config, std::uint64_t seed,
                                   PathPlanner planner)
        : map_(staticPart(std::move(map))), config_(validated(config)), seed_(seed), planner_(std::move(planner)),
          timer_(map_.vehicle, timingOptions(config_)), tracker_(config_.tracker)
    {
        if (!planner_)
            throw std::invalid_argument("replanning loop: no path planner");
        corridorBackoff_ = config_.replanRetry;
    }

    ReplanningLoop::~ReplanningLoop()
    {
        if (pending_.valid())
            pending_.wait();
    }

    bool ReplanningLoop::planPath(const CarState &from, const std::vector<StaticObstacle> &corridor, double timeLimit,
                                  std::vector<CurveSegment> &segments)
    {
        PlannedPath path =
            planner_({replanProblem(from, corridor), timeLimit, nextPlannerSeed(), config_.shortcutPaths});
        if (!path.found())
            return false;
        segments = std::move(path.segments);
        return true;
    }

    unsigned int ReplanningLoop::nextPlannerSeed()
    {
        // A fresh, reproducible, non-zero seed per attempt (0 would mean OMPL's global seeding).
        ++planAttempts_;
        return static_cast<unsigned int>((seed_ * 2654435761ULL + 97ULL * planAttempts_) % 4000000000ULL) + 1u;
    }

    bool ReplanningLoop::initialize()
    {
        const auto t0 = std::chrono::steady_clock::now();
        const PlannedPath path = planner_({map_, config_.initialPlanTime, nextPlannerSeed(), config_.shortcutPaths});
        const std::vector<CurveSegment> &segments = path.segments;
        bool ok = false;
        if (path.found())
        {
            CarState car;
            const PathNode first = segments.front().start;
            car.pose = first.pose;
            car.kappa = first.kappa;
            car.pathS = first.s;
            car.v = std::clamp(map_.start.v, 0.0, map_.vehicle.maxSpeed);
            motion_ = PlannedMotion(segments, {{0.0, car.pathS, 0.0}});
            // At rest the car stands until the warm-up is over; moving, it cannot wait.
            ok = car.v <= 0.0 ? true : timeRemaining(segments, car, motion_);
            if (ok)
                paths_.push_back(segments);
            else
                initialFailure_ = "no_safe_timing";
        }
        else
            initialFailure_ =
                toString(path.status == ScenarioPlanStatus::Solved ? ScenarioPlanStatus::NoPath : path.status);
        initialPlanningMs_ = millisecondsSince(t0);
        return ok;
    }

    timing::ObstacleList ReplanningLoop::cappedPredictions() const
    {
        timing::ObstacleList out;
        const double capAt = tracker_.lastScanTime() + config_.uncertaintyCapTime;
        for (const auto &p : tracker_.predictions())
            out.push_back(std::make_shared<CappedPrediction>(p, capAt, config_.uncertaintyInflation));
        return out;
    }

    bool ReplanningLoop::timeRemaining(const std::vector<CurveSegment> &segments, const CarState &car,
                                       PlannedMotion &out, double untilS, bool obstacleFree) const
    {
        GeometricPath junctions = segmentNodes(segments);
        if (untilS < junctions.back().s - MIN_SEGMENT)
        {
            // Timed only up to untilS, where the car stops (the creep of the occlusion handling).
            while (junctions.size() > 1 && junctions.back().s >= untilS - MIN_SEGMENT)
                junctions.pop_back();
            PathNode stop = pathStateAt(segments, untilS);
            stop.s = untilS;
            junctions.push_back(stop);
        }
        GeometricPath path;
        PathNode here = pathStateAt(segments, car.pathS);
        here.s = car.pathS;
        path.push_back(here);
        for (std::size_t i = 1; i < junctions.size(); ++i)
            if (junctions[i].s > car.pathS + MIN_SEGMENT)
                path.push_back(junctions[i]);
        if (path.size() == 1)
        {
            // At the end already (within MIN_SEGMENT): the last junction ends the path unless it is
            // right here, in which case the car simply stands.
            if (junctions.back().s > car.pathS + 1e-9)
                path.push_back(junctions.back());
            else
            {
                out = PlannedMotion(segments, {{car.t, car.pathS, 0.0}});
                return car.v <= 1e-9;
            }
        }
        timing::StartMotion start;
        start.time = car.t;
        start.speed = std::clamp(car.v, 0.0, map_.vehicle.maxSpeed);
        start.acceleration = std::clamp(car.a, -map_.vehicle.maxAccel, map_.vehicle.maxAccel);
        const timing::TimingResult r = timer_.plan(path, start, obstacleFree ? timing::ObstacleList{} : predictions_,
                                                   [&segments](double s) { return pathStateAt(segments, s); });
        if (!r.ok())
            return false;
        out = PlannedMotion::fromTrajectory(segments, r.trajectory, path.front().s);
        return !out.empty();
    }

    double ReplanningLoop::predictedClearance(const PlannedMotion &motion, double t,
                                              const timing::ObstacleList &obstacles, double stopBelow) const
    {
        if (motion.empty())
            return HUGE_VAL;
        const CircleFootprint car(map_.vehicle.length, map_.vehicle.width);
        // Samples every 0.1 s: between them a car circle moves at most vmax * 0.05 s from the nearer sample.
        constexpr double STEP = 0.1;
        const double margin = map_.vehicle.maxSpeed * STEP / 2.0;
        // The motion is followed for keepHorizon, then the car brakes at max_accel and stands: that
        // whole fallback must be clear up to the timing horizon (standing included: an obstacle may
        // drive into the waiting car). Driving on for a while is what lets a conflict far ahead, which
        // the drifting constant-velocity predictions make flicker from cycle to cycle, be settled by
        // the next cycles' re-timing; the stop after it keeps the car out of a place it cannot leave.
        const double keepUntil = t + config_.keepHorizon;
        const PlannedMotion stop = motion.braking(motion.stateAt(keepUntil), map_.vehicle.maxAccel);
        const double end = t + config_.timingHorizon;
        std::vector<double> offsets;
        double r = 0.0;
        double least = HUGE_VAL;
        for (double tau = t; tau <= end + 1e-9; tau += STEP)
        {
            const CarState s = tau <= keepUntil ? motion.stateAt(tau) : stop.stateAt(tau);
            const std::vector<Circle> circles = car.circlesAt(s.pose);
            for (const auto &p : obstacles)
            {
                p->coveringCircles(offsets, r);
                const Pose2 o = p->poseAt(tau);
                const double reach = r + p->uncertaintyRadius(tau) + margin;
                for (double d : offsets)
                {
                    const Eigen::Vector2d c(o.x + d * std::cos(o.theta), o.y + d * std::sin(o.theta));
                    for (const Circle &k : circles)
                        least = std::min(least, (k.centre - c).norm() - k.radius - reach);
                    if (least <= stopBelow)
                        return least;
                }
            }
        }
        return least;
    }

    bool ReplanningLoop::bestEscape(const std::vector<CurveSegment> &segments, const CarState &start,
                                    const timing::ObstacleList &threats, double baseline, PlannedMotion &out) const
    {
        // Timed without obstacles (no safe timing exists), stopping at a few distances along the new
        // path: the one whose predicted clearance is largest is the best way out of the swept region.
        double best = baseline + config_.escapeGain;
        bool found = false;
        for (const double fraction : {0.5, 1.0, 1.5, 2.0})
        {
            PlannedMotion candidate;
            if (!timeRemaining(segments, start, candidate, start.pathS + fraction * config_.partialReplanDistance,
                               true))
                continue;
            const double clearance = predictedClearance(candidate, start.t, threats);
            if (clearance > best)
            {
                best = clearance;
                out = std::move(candidate);
                found = true;
            }
        }
        return found;
    }

    timing::ObstacleList ReplanningLoop::movingTracks() const
    {
        timing::ObstacleList moving;
        const double capAt = tracker_.lastScanTime() + config_.uncertaintyCapTime;
        for (const timing::Track *track : tracker_.confirmedTracks())
            if (!track->standing && tracker_.lastScanTime() - track->bornAt >= config_.corridorTrackAge)
                moving.push_back(std::make_shared<CappedPrediction>(
                    std::make_shared<timing::ConstantVelocityPrediction>(tracker_.prediction(*track)), capAt,
                    config_.uncertaintyInflation));
        return moving;
    }

    bool ReplanningLoop::pathEntersCorridor(const std::vector<CurveSegment> &segments, double fromS,
                                            const std::vector<StaticObstacle> &corridor) const
    {
        if (corridor.empty() || segments.empty())
            return false;
        const double end = segments.back().end().s;
        // Rectangles every 0.5 m: the corridor's pieces are at least a car width across.
        for (double s = fromS;; s = std::min(s + 0.5, end))
        {
            const RectangleCorners r =
                orientedRectangle(pathStateAt(segments, s).pose, map_.vehicle.length, map_.vehicle.width);
            for (const StaticObstacle &o : corridor)
            {
                if (const auto *d = std::get_if<DiskObstacle>(&o);
                    d && rectangleIntersectsDisk(r, d->centre, d->radius))
                    return true;
                if (const auto *g = std::get_if<PolygonObstacle>(&o); g && rectangleIntersectsPolygon(r, g->vertices))
                    return true;
            }
            if (s >= end)
                return false;
        }
    }

    Scenario ReplanningLoop::replanProblem(const CarState &from, const std::vector<StaticObstacle> &corridor) const
    {
        Scenario problem = map_;
        problem.start.pose = from.pose;
        problem.start.kappa = std::clamp(from.kappa, -map_.vehicle.maxCurvature, map_.vehicle.maxCurvature);
        problem.start.v = std::clamp(from.v, 0.0, map_.vehicle.maxSpeed);
        // Tracked obstacles that have stopped become static, longer at both ends (they may drive off
        // along their length): the new path goes round them. The moving ones add their predicted swept
        // corridor where the ego could meet them (MotionCorridor.h), so the new path keeps out of their
        // way instead of re-finding the path the timing failed on.
        const RectangleCorners ego = orientedRectangle(from.pose, map_.vehicle.length, map_.vehicle.width);
        const RectangleCorners goal = orientedRectangle(map_.goal.pose, map_.vehicle.length, map_.vehicle.width);
        for (const timing::Track *track : tracker_.confirmedTracks())
        {
            if (!track->standing)
                continue;
            const Pose2 pose = tracker_.prediction(*track).poseAt(from.t);
            appendFootprintObstacle(problem.staticObstacles, track->shape, pose, config_.stoppedInflation,
                                    config_.stoppedDriveOffClearance);
            const auto *box = std::get_if<PolygonObstacle>(&problem.staticObstacles.back());
            if (box &&
                (rectangleIntersectsPolygon(ego, box->vertices) || rectangleIntersectsPolygon(goal, box->vertices)))
            {
                problem.staticObstacles.pop_back();
                appendFootprintObstacle(problem.staticObstacles, track->shape, pose, config_.stoppedInflation);
            }
        }
        problem.staticObstacles.insert(problem.staticObstacles.end(), corridor.begin(), corridor.end());
        return problem;
    }

    void ReplanningLoop::launchReplan(const CarState &from, const std::vector<StaticObstacle> &corridor, double t,
                                      double limit)
    {
        pendingStart_ = from;
        // Collected at the first cycle after the planning time has passed in simulated time too.
        pendingDue_ = t + std::ceil(limit / config_.cycle - 1e-9) * config_.cycle;
        pending_ = std::async(
            std::launch::async,
            [request = PathRequest{replanProblem(from, corridor), limit, nextPlannerSeed(), config_.shortcutPaths},
             planner = planner_]
            {
                const auto t0 = std::chrono::steady_clock::now();
                PlannedPath path = planner(request);
                ReplanResult r;
                r.found = path.found();
                if (r.found)
                    r.segments = std::move(path.segments);
                r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                return r;
            });
    }

    CycleReport ReplanningLoop::cycle(const EgoState &ego, const std::vector<timing::DetectionScan> &scans)
    {
        const double t = ego.t;
        CarState car;
        car.t = ego.t;
        car.pose = ego.pose;
        car.kappa = ego.kappa;
        car.v = ego.v;
        car.a = ego.a;
        car.pathS = motion_.stateAt(t).pathS;
        auto t0 = std::chrono::steady_clock::now();
        CycleReport rec;
        rec.t = t;
        for (const timing::DetectionScan &scan : scans)
            tracker_.processScan(scan);
        predictions_ = cappedPredictions();
        rec.tracks = static_cast<int>(predictions_.size());

        if (t + 1e-9 < config_.startupDelay && car.v <= 0.0 && replans() == 0)
        {
            rec.outcome = CycleOutcome::Warmup;
            rec.reason = "standing at the start until the tracker has confirmed what it sees";
            rec.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            return rec;
        }
        if (!driveOffChecked_)
        {
            // The first path was planned before anything was seen. Standing at the start with the tracks
            // now known, it is planned again with their corridor if it runs into one; the car has not
            // moved, so this is part of the initial plan, not of a cycle.
            driveOffChecked_ = true;
            const auto p0 = std::chrono::steady_clock::now();
            const std::vector<StaticObstacle> corridor =
                config_.corridor.horizon > 0.0 ? motionCorridor(movingTracks(), car, map_, config_.corridor)
                                               : std::vector<StaticObstacle>{};
            std::vector<CurveSegment> segments;
            if (car.v <= 0.0 && replans() == 0 && pathEntersCorridor(motion_.segments(), car.pathS, corridor))
            {
                // The full corridor (uncertainty included) can close a road; then the light one.
                CorridorParams light = config_.corridor;
                light.uncertaintyScale = 0.0;
                if (planPath(car, corridor, config_.standingPlanTime, segments) ||
                    planPath(car, motionCorridor(movingTracks(), car, map_, light), config_.standingPlanTime, segments))
                {
                    paths_.front() = segments;
                    motion_ = PlannedMotion(segments, {{t, segments.front().start.s, 0.0}});
                }
            }
            const auto p1 = std::chrono::steady_clock::now();
            initialPlanningMs_ += std::chrono::duration<double, std::milli>(p1 - p0).count();
            t0 += p1 - p0;
        }
        car.pathS = motion_.stateAt(t).pathS; // changed only when the drive-off check replaced the path
        if (config_.occlusion)
        {
            // What the sensor cannot see of the path ahead may hold a car coming the other way.
            const std::optional<MovingObstacle> phantom = occlusionPhantom(
                motion_.segments(), car.pathS, t, Eigen::Vector2d(car.pose.x, car.pose.y), map_, config_.phantom);
            if (phantom)
                predictions_.push_back(std::make_shared<CappedPrediction>(
                    std::make_shared<timing::ScriptedObstaclePrediction>(*phantom), t, config_.uncertaintyInflation));
            rec.phantom = phantom.has_value();
        }
        PlannedMotion next;
        bool timed = timeRemaining(motion_.segments(), car, next);
        if (rec.phantom && (!timed || next.stateAt(t + 1.0).pathS < car.pathS + 0.1))
        {
            // Waiting for the phantom (or no safe timing at all) where the view is blocked: the phantom
            // comes back every cycle until the car sees more, so the car creeps a little forward when
            // that short move and the stop after it are safe.
            PlannedMotion creep;
            if (timeRemaining(motion_.segments(), car, creep, car.pathS + config_.creepDistance) &&
                motionClear(creep, t))
            {
                next = std::move(creep);
                timed = true;
            }
        }
        if (timed)
            failingSince_ = -1.0;
        else if (failingSince_ < 0.0)
            failingSince_ = t;
        // Standing is not automatically safe: when no safe timing exists and braking to a stop here is
        // not clear either (a track is predicted to sweep this place), the loop escapes: replans at
        // once with a larger budget and takes the motion with the largest predicted clearance.
        // Only moving tracks count as sweeping: a stopped one's drifting prediction is no reason to
        // leave (the replan treats it as static and goes round it).
        PlannedMotion brake;
        double brakeClearance = HUGE_VAL;
        timing::ObstacleList threats;
        if (!timed)
        {
            brake = motion_.braking(car, map_.vehicle.maxAccel);
            threats = movingTracks();
            brakeClearance = predictedClearance(brake, t, threats);
        }
        const bool escaping = !timed && brakeClearance <= 0.0;
        double keepClearance = HUGE_VAL;
        if (escaping)
            keepClearance = predictedClearance(motion_, t, threats);

        // A path replan launched earlier ran in the background from where the car is now, unless the
        // motion changed since (then it does not join and is dropped). Waiting for it is not this
        // cycle's work: it is planning time between the cycles, reported as replanMs.
        bool replanned = false;
        if (pending_.valid() && t + 1e-9 >= pendingDue_)
        {
            const auto w0 = std::chrono::steady_clock::now();
            const ReplanResult r = pending_.get();
            t0 += std::chrono::steady_clock::now() - w0;
            rec.replanMs = r.ms;
            PlannedMotion candidate;
            CarState start = car;
            const bool joins = std::hypot(car.pose.x - pendingStart_.pose.x, car.pose.y - pendingStart_.pose.y) < 1e-6;
            // The planner's path starts within ~1 mm of the requested pose; a larger offset is not a join.
            const bool starts = r.found && std::hypot(r.segments.front().start.pose.x - car.pose.x,
                                                      r.segments.front().start.pose.y - car.pose.y) < 0.01;
            if (starts && joins)
            {
                start.pathS = r.segments.front().start.s;
                // Adopted when it is timed safely and either the current path has no safe timing or the
                // new one arrives clearly earlier (a slower detour is not taken).
                replanned = timeRemaining(r.segments, start, candidate) &&
                            (!timed || candidate.endTime() < next.endTime() - config_.replanGain);
                // With no safe timing on either path, the new one is still taken for its first
                // partialReplanDistance, stopping there, when that and standing there are safe: it
                // gets the car out of a place where standing is not (Bypass: the oncoming car's line).
                if (!replanned && !timed &&
                    timeRemaining(r.segments, start, candidate, start.pathS + config_.partialReplanDistance) &&
                    motionClear(candidate, t))
                    replanned = true;
                if (!replanned && escaping &&
                    bestEscape(r.segments, start, threats, std::max(brakeClearance, keepClearance), candidate))
                {
                    replanned = true;
                    rec.escape = true;
                }
            }
            if (replanned)
            {
                paths_.push_back(r.segments);
                next = std::move(candidate);
                failingSince_ = -1.0;
                failedReplans_ = 0;
                corridorBackoff_ = config_.replanRetry;
                nextCorridorAttempt_ = t + config_.replanTimer;
            }
            else
            {
                ++failedReplans_;
                if (!timed)
                    failingSince_ = t; // a failed replan restarts the timer
                nextCorridorAttempt_ = t + corridorBackoff_;
                corridorBackoff_ = std::min(2.0 * corridorBackoff_, config_.replanBackoffMax);
            }
        }

        // A replan is launched when the timer runs out (timing kept failing) or when the path runs into
        // the corridor of a moving track (it will meet that track); failed attempts back off.
        bool launch = false;
        std::vector<StaticObstacle> corridor;
        if (!replanned)
        {
            if (config_.corridor.horizon > 0.0)
                corridor = motionCorridor(movingTracks(), car, map_, config_.corridor);
            const bool timerDue = !timed && t - failingSince_ >= config_.replanTimer - 1e-9;
            const bool corridorDue =
                t + 1e-9 >= nextCorridorAttempt_ && pathEntersCorridor(motion_.segments(), car.pathS, corridor);
            launch = timerDue || corridorDue || escaping;
        }

        if (replanned)
        {
            motion_ = std::move(next);
            rec.outcome = rec.escape ? CycleOutcome::Escaping : CycleOutcome::Replanned;
        }
        else if (timed)
        {
            motion_ = std::move(next);
            rec.outcome = CycleOutcome::Timed;
        }
        else if (motionClear(motion_, t))
            rec.outcome = CycleOutcome::Kept;
        else if (escaping && keepClearance > brakeClearance + config_.escapeGain)
            rec.outcome = CycleOutcome::Escaping; // an escape under way: braking would stop it in the way
        else
        {
            motion_ = std::move(brake);
            rec.outcome = CycleOutcome::Braking;
        }
        if (launch && !pending_.valid())
        {
            rec.replanAttempted = true;
            if (failedReplans_ % 2 == 1 && config_.corridor.horizon > 0.0)
            {
                // Every other attempt after a failure: the light corridor (see the drive-off check).
                CorridorParams light = config_.corridor;
                light.uncertaintyScale = 0.0;
                corridor = motionCorridor(movingTracks(), car, map_, light);
            }
            const CarState here = motion_.stateAt(t);
            const double standingTime = escaping ? config_.escapePlanTime : config_.standingPlanTime;
            const CarState later = motion_.stateAt(t + standingTime + config_.cycle);
            if (here.v <= 0.0 && later.v <= 0.0 && std::abs(later.pathS - here.pathS) < 1e-9)
                launchReplan(here, corridor, t, standingTime); // standing: time to plan
            else // from where this cycle's motion puts the car at the next cycle, when it is collected
                launchReplan(motion_.stateAt(t + config_.cycle), corridor, t, config_.replanPlanTime);
        }
        rec.reason = toString(rec.outcome);
        rec.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return rec;
    }
} // namespace lastmile::replanning
