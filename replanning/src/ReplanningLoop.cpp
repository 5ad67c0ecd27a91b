#include "lastmile/replanning/ReplanningLoop.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <variant>

#include "lastmile/core/CpuTime.h"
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

        /** The creep past a phantom is tried when the timing does not get the car this far ahead... */
        constexpr double CREEP_PROGRESS = 0.1;
        /** ...within this time, s: it is waiting for the phantom. */
        constexpr double CREEP_LOOKAHEAD = 1.0;

        /** The stop distances an escape tries along a new path, in partialReplanDistance: a few, from
            a short move out of the sweep to twice the partial replan. */
        constexpr std::array<double, 4> ESCAPE_STOP_FRACTIONS{0.5, 1.0, 1.5, 2.0};

        /** A car this close before a cusp is on it (the curves' rounding), m: it drives the next stretch's way. */
        constexpr double CUSP_SNAP = 1e-6;
        /** The share of the acceleration limit a speed limit past a pedestrian assumes braking at. */
        constexpr double PASSING_BRAKE_SHARE = 0.9;
        /** m between the poses at which a stretch is checked for pedestrians beside the way. */
        constexpr double PASSING_SAMPLE_STEP = 0.5;

        /** The stop distances of a back-out, in the forward stretch behind the car (up to MAX_BACK_OUT),
            longest first: the first one clearer than braking is taken. */
        constexpr std::array<double, 4> BACK_OUT_FRACTIONS{1.0, 0.75, 0.5, 0.25};
        /** The longest back-out, m, and the shortest stretch behind the car worth backing along. */
        constexpr double MAX_BACK_OUT = 30.0;
        constexpr double MIN_BACK_OUT = 1.0;
        /** A moving car backs out from a little beyond its braking distance (a stop within max_accel), m. */
        constexpr double BACK_OUT_STOP_MARGIN = 0.05;
        /** m beyond the timing's reach of a standing track that a replan keeps off it: the planner's
            exact footprint check may pass at the obstacle's edge, the timing must not fail there. */
        constexpr double STANDING_GROWTH_MARGIN = 0.05;

        /** The refuges an escape tries, in the car's frame: this far ahead, m (a lane change of the side
            offsets at the car's turning radius and curvature rate needs about 8 m)... */
        constexpr std::array<double, 3> REFUGE_AHEAD{8.0, 12.0, 16.0};
        /** ...and this far to its left (+) or right (-), m: about a lane's width over. */
        constexpr std::array<double, 4> REFUGE_SIDE{2.5, -2.5, 3.5, -3.5};
        /** A refuge's rectangle grown by this on every side is clear of the replan's static obstacles, m. */
        constexpr double REFUGE_MARGIN = 0.3;
        /** The refuge leg's goal tolerances, m and rad: the car stops wherever that leg ends. */
        constexpr double REFUGE_POSITION_TOLERANCE = 0.75;
        constexpr double REFUGE_HEADING_TOLERANCE = 0.3;
        /** Predicted clearances are sampled this far apart in time, s. */
        constexpr double CLEARANCE_STEP = 0.1;
        /** A standing track's held reach stops this far short of the car's circles, m: more than the
            timing's sweep covers of a stretch reach beyond the car's circles at its start (twice
            SafeIntervalOptions::sweepInflation, 0.1 m), and the estimate's jitter. */
        constexpr double STANDING_REACH_GAP = 0.25;

        /** The least distances at time \e tau between \e circles (the car's) and \e obstacles' covering
            circles grown by \e margin: those also grown by their prediction's uncertainty, and (with
            \e bodies, else HUGE_VAL) the bodies on their predicted lines. One pass over the obstacles. */
        struct CirclesClearance
        {
            double grown{HUGE_VAL};
            double bodies{HUGE_VAL};
        };
        CirclesClearance circlesClearance(const std::vector<Circle> &circles, double tau,
                                          const timing::ObstacleList &obstacles, double margin, bool bodies)
        {
            std::vector<double> offsets;
            double r = 0.0;
            CirclesClearance least;
            for (const auto &p : obstacles)
            {
                p->coveringCircles(offsets, r);
                const Pose2 o = p->poseAt(tau);
                const double bodyReach = r + margin, reach = r + p->uncertaintyRadius(tau) + margin;
                for (double d : offsets)
                {
                    const Eigen::Vector2d c(o.x + d * std::cos(o.theta), o.y + d * std::sin(o.theta));
                    for (const Circle &k : circles)
                    {
                        const double gap = (k.centre - c).norm() - k.radius;
                        least.grown = std::min(least.grown, gap - reach);
                        if (bodies)
                            least.bodies = std::min(least.bodies, gap - bodyReach);
                    }
                }
            }
            return least;
        }

        /** True when the rectangle \e r overlaps \e o, a disk or polygon (the loop's own stand-ins and
            corridor pieces; other kinds: false). */
        bool rectangleIntersects(const RectangleCorners &r, const StaticObstacle &o)
        {
            if (const auto *d = std::get_if<DiskObstacle>(&o))
                return rectangleIntersectsDisk(r, d->centre, d->radius);
            const auto *g = std::get_if<PolygonObstacle>(&o);
            return g && rectangleIntersectsPolygon(r, g->vertices);
        }

        /** The piece of \e segments between arc lengths \e s0 < \e s1 (exact sub-curves), s as on the path. */
        std::vector<CurveSegment> pathPiece(const std::vector<CurveSegment> &segments, double s0, double s1)
        {
            std::vector<CurveSegment> out;
            for (const CurveSegment &seg : segments)
            {
                const double length = seg.curve.length();
                const double u0 = std::clamp(s0 - seg.start.s, 0.0, length);
                const double u1 = std::clamp(s1 - seg.start.s, 0.0, length);
                if (u1 - u0 < 1e-9)
                    continue;
                if (u0 == 0.0 && u1 == length)
                {
                    out.push_back(seg);
                    continue;
                }
                CurveSegment piece{seg.at(u0), seg.curve.subCurve(u0, u1)};
                piece.start.s = seg.start.s + u0;
                out.push_back(piece);
            }
            return out;
        }

        /** \e trail (the path driven before \e path) and \e path as one path, \e path's arc lengths kept. */
        std::vector<CurveSegment> withTrail(std::vector<CurveSegment> trail, const std::vector<CurveSegment> &path)
        {
            if (trail.empty())
                return path;
            const double shift = path.front().start.s - (trail.back().start.s + trail.back().curve.length());
            for (CurveSegment &seg : trail)
                seg.start.s += shift;
            trail.insert(trail.end(), path.begin(), path.end());
            return trail;
        }

        /** The arc length of the last cusp of \e segments at or before \e s, or the path's start. */
        double lastCuspAtOrBefore(const std::vector<CurveSegment> &segments, double s)
        {
            double cusp = segments.front().start.s;
            for (std::size_t j = 1; j < segments.size() && segments[j].start.s <= s; ++j)
                if (segments[j].start.reverse != segments[j - 1].start.reverse)
                    cusp = segments[j].start.s;
            return cusp;
        }

        double millisecondsSince(std::chrono::steady_clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }

        /** The corridor without the predictions' uncertainty: the fallback when the full one closed the road. */
        CorridorParams lightCorridor(CorridorParams params)
        {
            params.uncertaintyScale = 0.0;
            return params;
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
        PlannedPath path = planner_(pathRequest(replanProblem(from, corridor), timeLimit));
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

    PathRequest ReplanningLoop::pathRequest(Scenario problem, double timeLimit)
    {
        PathRequest request;
        request.problem = std::move(problem);
        request.timeLimit = timeLimit;
        request.seed = nextPlannerSeed();
        request.firstSolution = config_.firstSolution;
        request.objective = config_.objective;
        request.improvementShare = config_.improvementShare;
        return request;
    }

    bool ReplanningLoop::initialize()
    {
        const auto t0 = std::chrono::steady_clock::now();
        const PlannedPath path = planner_(pathRequest(map_, config_.initialPlanTime));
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

    std::shared_ptr<const timing::ObstaclePrediction> ReplanningLoop::trackPrediction(const timing::Track &track) const
    {
        const double t = tracker_.lastScanTime();
        const double capTime = track.standing ? config_.standingUncertaintyCapTime : config_.uncertaintyCapTime;
        const auto held = standingReach_.find(track.id);
        auto capped = std::make_shared<CappedPrediction>(
            std::make_shared<timing::ConstantVelocityPrediction>(tracker_.prediction(track)), t + capTime,
            config_.uncertaintyInflation, track.standing && held != standingReach_.end() ? held->second : HUGE_VAL);
        const timing::ManeuverLimits &limits =
            track.shape.type == ObstacleShape::Type::Disk ? config_.pedestrianManeuvers : config_.carManeuvers;
        if (track.standing || !limits.active())
            return capped;
        return std::make_shared<timing::ManeuverEnvelopePrediction>(std::move(capped), t, limits);
    }

    void ReplanningLoop::holdStandingReaches(const CarState &car)
    {
        // Every timing would start inside such a radius, and the car could never leave. The held reach
        // stops STANDING_REACH_GAP short of where the car's circles are (room for the timing's sweep
        // covers of a first stretch away, and for the estimate's jitter); the replan's stand-in is grown
        // to it, so a path round the track passes it no closer. Timed motions keep the car outside it;
        // it is lowered only when braking (untimed) brought the car closer than that, and kept while
        // the track stands.
        const std::vector<Circle> circles =
            CircleFootprint(map_.vehicle.length, map_.vehicle.width).circlesAt(car.pose);
        const std::map<int, double> previous = std::move(standingReach_);
        standingReach_.clear(); // trackPrediction() below: the full radii
        for (const timing::Track *track : tracker_.confirmedTracks())
        {
            if (!track->standing)
                continue;
            const std::shared_ptr<const timing::ObstaclePrediction> p = trackPrediction(*track);
            const double full = p->uncertaintyRadius(car.t + config_.timingHorizon);
            const double gap = circlesClearance(circles, car.t, {p}, 0.0, true).bodies;
            const auto held = previous.find(track->id);
            if (held != previous.end() && held->second <= gap)
                standingReach_[track->id] = held->second;
            else if (held != previous.end() || gap < full)
                standingReach_[track->id] = std::max(0.0, gap - STANDING_REACH_GAP);
        }
    }

    timing::ObstacleList ReplanningLoop::cappedPredictions() const
    {
        timing::ObstacleList out;
        for (const timing::Track *track : tracker_.confirmedTracks())
            out.push_back(trackPrediction(*track));
        return out;
    }

    void ReplanningLoop::limitSpeedPastPedestrians(const std::vector<CurveSegment> &segments, GeometricPath &path,
                                                   double startSpeed) const
    {
        if (!std::isfinite(config_.pedestrianPassingSpeed))
            return;
        std::vector<Eigen::Vector2d> people;
        std::vector<double> reach; // body radius + passing distance
        for (const timing::Track *track : tracker_.confirmedTracks())
            if (track->shape.type == ObstacleShape::Type::Disk)
            {
                people.push_back(track->filter.position());
                reach.push_back(track->shape.radius + config_.pedestrianPassingDistance);
            }
        if (people.empty())
            return;
        const CircleFootprint car(map_.vehicle.length, map_.vehicle.width);
        const double brake = PASSING_BRAKE_SHARE * map_.vehicle.maxAccel;
        auto near = [&](double s)
        {
            const std::array<Eigen::Vector2d, 4> body = car.rectangleCorners(pathStateAt(segments, s).pose);
            for (std::size_t j = 0; j < people.size(); ++j)
                if (polygonDiskDistance(body, people[j], reach[j]) <= 0.0)
                    return true;
            return false;
        };
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            const double a = path[i].s, b = path[i + 1].s;
            const int samples = static_cast<int>(std::ceil((b - a) / PASSING_SAMPLE_STEP));
            bool passes = false;
            for (int k = 0; k <= samples && !passes; ++k)
                passes = near(a + (b - a) * k / samples);
            if (!passes)
                continue;
            // The car cannot be slower than braking from its speed now gets it there.
            const double braked =
                i == 0 ? startSpeed : std::sqrt(std::max(0.0, startSpeed * startSpeed - 2.0 * brake * (a - path[0].s)));
            path[i].speedLimit = std::max(config_.pedestrianPassingSpeed, braked);
        }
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
        // The car drives the way of the stretch ahead (standing on a cusp: the next stretch's way); moving
        // the other way, it must stop first.
        here.reverse = reversedAt(segments, car.pathS + CUSP_SNAP);
        const double speed = here.reverse ? -car.v : car.v;
        if (speed < -1e-9)
            return false;
        path.push_back(here);
        // A cusp ahead is kept however close: the car must stop there.
        for (std::size_t i = 1; i < junctions.size(); ++i)
            if (junctions[i].s > car.pathS + MIN_SEGMENT ||
                (junctions[i].reverse != junctions[i - 1].reverse && junctions[i].s > car.pathS + CUSP_SNAP))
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
                return std::abs(car.v) <= 1e-9;
            }
        }
        timing::StartMotion start;
        start.time = car.t;
        // Both along the direction of the first segment, as the timing takes them.
        start.speed = std::clamp(speed, 0.0, here.reverse ? map_.vehicle.maxReverseSpeed : map_.vehicle.maxSpeed);
        start.acceleration = std::clamp(here.reverse ? -car.a : car.a, -map_.vehicle.maxAccel, map_.vehicle.maxAccel);
        limitSpeedPastPedestrians(segments, path, start.speed);
        const timing::TimingResult r = timer_.plan(path, start, obstacleFree ? timing::ObstacleList{} : predictions_,
                                                   [&segments](double s) { return pathStateAt(segments, s); });
        if (!r.ok())
            return false;
        out = PlannedMotion::fromTrajectory(segments, r.trajectory, path.front().s);
        return !out.empty();
    }

    ReplanningLoop::PredictedContact ReplanningLoop::scanFallback(const PlannedMotion &motion, double t,
                                                                  const timing::ObstacleList &obstacles,
                                                                  double stopBelow, double followUntil,
                                                                  double scanUntil, bool findContact) const
    {
        PredictedContact out;
        if (motion.empty())
            return out;
        const CircleFootprint car(map_.vehicle.length, map_.vehicle.width);
        // Between samples a car circle moves at most vmax * CLEARANCE_STEP / 2 from the nearer sample.
        const double margin = map_.vehicle.topSpeed() * CLEARANCE_STEP / 2.0;
        // The motion is followed for keepHorizon, then the car brakes at max_accel and stands: that
        // whole fallback must be clear up to the timing horizon (standing included: an obstacle may
        // drive into the waiting car). Driving on for a while is what lets a conflict far ahead, which
        // the drifting constant-velocity predictions make flicker from cycle to cycle, be settled by
        // the next cycles' re-timing; the stop after it keeps the car out of a place it cannot leave.
        // An escape that ends in a stop is followed to it (followUntil).
        const double keepUntil = std::max(t + config_.keepHorizon, followUntil);
        const PlannedMotion stop = motion.braking(motion.stateAt(keepUntil), map_.vehicle.maxAccel);
        const double end = std::min(t + config_.timingHorizon, scanUntil);
        for (double tau = t; tau <= end + 1e-9; tau += CLEARANCE_STEP)
        {
            const CarState s = tau <= keepUntil ? motion.stateAt(tau) : stop.stateAt(tau);
            const std::vector<Circle> circles = car.circlesAt(s.pose);
            const CirclesClearance c = circlesClearance(circles, tau, obstacles, margin, findContact);
            out.add(tau, c.grown, c.bodies);
            if (out.clearance <= stopBelow)
                break;
        }
        return out;
    }

    bool ReplanningLoop::clearerBy(const PredictedContact &a, const PredictedContact &b, double clearanceGain) const
    {
        const double gain = contactGain();
        if (a.time > b.time + gain)
            return true;
        if (a.time < b.time - gain)
            return false;
        return a.clearance > b.clearance + clearanceGain;
    }

    std::optional<Pose2> ReplanningLoop::bestRefuge(const CarState &from, const Scenario &problem,
                                                    const timing::ObstacleList &threats,
                                                    const PredictedContact &baseline) const
    {
        const CircleFootprint car(map_.vehicle.length, map_.vehicle.width);
        const double vmax = map_.vehicle.topSpeed();
        const double margin = vmax * CLEARANCE_STEP / 2.0;
        const double end = from.t + config_.timingHorizon;
        PredictedContact best = baseline;
        const bool byContact = std::isfinite(contactGain());
        std::optional<Pose2> refuge;
        for (const double ahead : REFUGE_AHEAD)
            for (const double side : REFUGE_SIDE)
            {
                const Pose2 pose = compose(from.pose, {ahead, side, 0.0});
                const RectangleCorners r = orientedRectangle(pose, map_.vehicle.length + 2.0 * REFUGE_MARGIN,
                                                             map_.vehicle.width + 2.0 * REFUGE_MARGIN);
                if (!rectangleInsideBounds(r, problem.bounds) ||
                    std::any_of(problem.staticObstacles.begin(), problem.staticObstacles.end(),
                                [&r](const StaticObstacle &o) { return rectangleIntersects(r, o); }))
                    continue;
                // Standing there from the earliest the car could arrive.
                const std::vector<Circle> circles = car.circlesAt(pose);
                PredictedContact standing;
                for (double tau = from.t + ahead / vmax; tau <= end + 1e-9; tau += CLEARANCE_STEP)
                {
                    const CirclesClearance c = circlesClearance(circles, tau, threats, margin, byContact);
                    standing.add(tau, c.grown, c.bodies);
                }
                // The first must be clearer than standing here, a later one than the best so far.
                if (refuge ? clearerBy(standing, best, 0.0) : clearer(standing, best))
                {
                    best = standing;
                    refuge = pose;
                }
            }
        return refuge;
    }

    bool ReplanningLoop::bestEscape(const std::vector<CurveSegment> &segments, const CarState &start,
                                    const timing::ObstacleList &threats, const PredictedContact &baseline,
                                    PlannedMotion &out) const
    {
        // Timed without obstacles (no safe timing exists), stopping at a few distances along the new
        // path: the one predicted clearest is the best way out of the swept region.
        PredictedContact best = baseline;
        bool found = false;
        for (const double fraction : ESCAPE_STOP_FRACTIONS)
        {
            PlannedMotion candidate;
            if (!timeRemaining(segments, start, candidate, start.pathS + fraction * config_.partialReplanDistance,
                               true))
                continue;
            const PredictedContact contact = predictedContact(candidate, start.t, threats);
            if (found ? clearerBy(contact, best, 0.0) : clearer(contact, best))
            {
                best = contact;
                out = std::move(candidate);
                found = true;
            }
        }
        return found;
    }

    timing::ObstacleList ReplanningLoop::movingTracks() const
    {
        timing::ObstacleList moving;
        for (const timing::Track *track : tracker_.confirmedTracks())
            if (!track->standing && tracker_.lastScanTime() - track->bornAt >= config_.corridorTrackAge)
                moving.push_back(trackPrediction(*track));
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
                if (rectangleIntersects(r, o))
                    return true;
            if (s >= end)
                return false;
        }
    }

    double ReplanningLoop::standingGrowth(const timing::Track &track) const
    {
        // The timing keeps the car's circles off the track's covering circles grown by its prediction's
        // (capped) radius and the sweep inflation; a box's circles stand out of its sides.
        const ObstacleShape &shape = track.shape;
        const double sides = shape.type == ObstacleShape::Type::Disk
                                 ? 0.0
                                 : CircleFootprint::circleRadius(shape.length, shape.width) - shape.width / 2.0;
        const double reach =
            trackPrediction(track)->uncertaintyRadius(tracker_.lastScanTime() + config_.timingHorizon) +
            timer_.options().sweepInflation + sides;
        return std::max(config_.stoppedInflation, reach + STANDING_GROWTH_MARGIN);
    }

    Scenario ReplanningLoop::replanProblem(const CarState &from, const std::vector<StaticObstacle> &corridor) const
    {
        Scenario problem = map_;
        problem.start.pose = from.pose;
        problem.start.kappa = std::clamp(from.kappa, -map_.vehicle.maxCurvature, map_.vehicle.maxCurvature);
        // The search does not use the start speed (a path is geometry; adoption times it from the car's
        // own signed state and its direction's limit): a Scenario's start speed is forward, within max_speed.
        problem.start.v = std::clamp(std::abs(from.v), 0.0, map_.vehicle.maxSpeed);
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
            appendFootprintObstacle(problem.staticObstacles, track->shape, pose, standingGrowth(*track),
                                    config_.stoppedDriveOffClearance);
            if (rectangleIntersects(ego, problem.staticObstacles.back()) ||
                rectangleIntersects(goal, problem.staticObstacles.back()))
            {
                problem.staticObstacles.pop_back();
                appendFootprintObstacle(problem.staticObstacles, track->shape, pose, config_.stoppedInflation);
            }
        }
        problem.staticObstacles.insert(problem.staticObstacles.end(), corridor.begin(), corridor.end());
        return problem;
    }

    void ReplanningLoop::launchReplan(const CarState &from, const Scenario &problem, double t, double limit,
                                      const std::optional<Pose2> &refuge)
    {
        pendingStart_ = from;
        // Collected at the first cycle after the planning time has passed in simulated time too.
        pendingDue_ = t + std::ceil(limit / config_.cycle - 1e-9) * config_.cycle;
        if (!refuge)
        {
            pending_ = std::async(std::launch::async, [request = pathRequest(problem, limit), planner = planner_]
                                  { return timedReplan([&] { return directPath(planner, request); }); });
            return;
        }
        Scenario toRefuge = problem;
        toRefuge.goal = {*refuge, REFUGE_POSITION_TOLERANCE, REFUGE_HEADING_TOLERANCE};
        pending_ = std::async(std::launch::async, [first = pathRequest(std::move(toRefuge), limit / 2.0),
                                                   onward = pathRequest(problem, limit / 2.0), planner = planner_]
                              { return timedReplan([&] { return refugePath(planner, first, onward); }); });
    }

    ReplanningLoop::ReplanResult ReplanningLoop::timedReplan(const std::function<ReplanResult()> &plan)
    {
        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = threadCpuSeconds();
        ReplanResult r = plan();
        r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        r.cpuMs = 1000.0 * (threadCpuSeconds() - cpu0);
        return r;
    }

    ReplanningLoop::ReplanResult ReplanningLoop::directPath(const PathPlanner &planner, const PathRequest &request)
    {
        PlannedPath path = planner(request);
        ReplanResult r;
        r.found = path.found();
        if (r.found)
            r.segments = std::move(path.segments);
        return r;
    }

    ReplanningLoop::ReplanResult ReplanningLoop::refugePath(const PathPlanner &planner, const PathRequest &toRefuge,
                                                            PathRequest onward)
    {
        // The car stops at the refuge and does not steer while standing: the onward path starts with the
        // curvature the first one ends with.
        ReplanResult r = directPath(planner, toRefuge);
        if (!r.found)
            return r;
        const PathNode stop = r.segments.back().end();
        onward.problem.start = {stop.pose, stop.kappa, 0.0};
        const ReplanResult rest = directPath(planner, onward);
        if (!rest.found)
            return {};
        r.refugeS = stop.s;
        r.segments = joinStretches({r.segments, rest.segments});
        return r;
    }

    ReplanningLoop::CycleContext::CycleContext(const EgoState &ego, double pathS,
                                               const std::vector<timing::DetectionScan> &scans)
        : scans(scans), start(std::chrono::steady_clock::now())
    {
        car.t = ego.t;
        car.pose = ego.pose;
        car.kappa = ego.kappa;
        car.pathS = pathS;
        car.v = ego.v;
        car.a = ego.a;
        report.t = ego.t;
    }

    void ReplanningLoop::recordWait(const EgoState &ego)
    {
        if (std::abs(ego.v) <= 0.0)
        {
            if (!waits())
                wait_ = {ego.t, ego.pose, 0};
        }
        else if (std::hypot(ego.pose.x - wait_.pose.x, ego.pose.y - wait_.pose.y) > config_.standingReleaseDistance)
            wait_ = {};
    }

    CycleReport ReplanningLoop::cycle(const EgoState &ego, const std::vector<timing::DetectionScan> &scans)
    {
        const double cpu0 = threadCpuSeconds();
        recordWait(ego);
        CycleContext c(ego, motion_.stateAt(ego.t).pathS, scans);
        for (CycleState state = CycleState::Tracking; state != CycleState::Done;)
            state = step(state, c);
        c.report.planningMs = millisecondsSince(c.start);
        c.report.cpuMs = 1000.0 * (threadCpuSeconds() - cpu0);
        return std::move(c.report);
    }

    ReplanningLoop::CycleState ReplanningLoop::step(CycleState state, CycleContext &c)
    {
        switch (state)
        {
        case CycleState::Tracking:
            return track(c);
        case CycleState::WarmingUp:
            return warmUp(c);
        case CycleState::CheckingDriveOff:
            return checkDriveOff(c);
        case CycleState::AddingPhantom:
            return addPhantom(c);
        case CycleState::Timing:
            return timeRemainingPath(c);
        case CycleState::AssessingStop:
            return assessStop(c);
        case CycleState::CollectingReplan:
            return collectReplan(c);
        case CycleState::AdoptingReplan:
            return adoptReplan(c);
        case CycleState::Scheduling:
            return schedule(c);
        case CycleState::ChoosingFallback:
            return chooseFallback(c);
        case CycleState::Driving:
            return drive(c);
        case CycleState::Keeping:
            return keep(c);
        case CycleState::ContinuingEscape:
            return continueEscape(c);
        case CycleState::BackingOut:
            return backAway(c);
        case CycleState::Braking:
            return brake(c);
        case CycleState::LaunchingReplan:
            return launch(c);
        case CycleState::Done:
            break;
        }
        return CycleState::Done;
    }

    ReplanningLoop::CycleState ReplanningLoop::track(CycleContext &c)
    {
        for (const timing::DetectionScan &scan : c.scans)
            tracker_.processScan(scan);
        holdStandingReaches(c.car);
        predictions_ = cappedPredictions();
        c.report.tracks = static_cast<int>(predictions_.size());
        const bool atStartBeforeWarmup =
            c.car.t + 1e-9 < config_.startupDelay && std::abs(c.car.v) <= 0.0 && replans() == 0;
        return atStartBeforeWarmup ? CycleState::WarmingUp : CycleState::CheckingDriveOff;
    }

    ReplanningLoop::CycleState ReplanningLoop::warmUp(CycleContext &c)
    {
        c.report.outcome = CycleOutcome::Warmup;
        c.report.reason = "standing at the start until the tracker has confirmed what it sees";
        return CycleState::Done;
    }

    ReplanningLoop::CycleState ReplanningLoop::checkDriveOff(CycleContext &c)
    {
        if (driveOffChecked_)
            return CycleState::AddingPhantom;
        // The first path was planned before anything was seen. Standing at the start with the tracks
        // now known, it is planned again with their corridor if it runs into one; the car has not
        // moved, so this is part of the initial plan, not of a cycle.
        driveOffChecked_ = true;
        const auto p0 = std::chrono::steady_clock::now();
        std::vector<CurveSegment> segments;
        if (std::abs(c.car.v) <= 0.0 && replans() == 0 && planAroundCorridor(c.car, segments))
        {
            paths_.front() = segments;
            motion_ = PlannedMotion(segments, {{c.car.t, segments.front().start.s, 0.0}});
            c.car.pathS = motion_.stateAt(c.car.t).pathS;
        }
        const auto p1 = std::chrono::steady_clock::now();
        initialPlanningMs_ += std::chrono::duration<double, std::milli>(p1 - p0).count();
        c.start += p1 - p0;
        return CycleState::AddingPhantom;
    }

    bool ReplanningLoop::planAroundCorridor(const CarState &car, std::vector<CurveSegment> &segments)
    {
        if (config_.corridor.horizon <= 0.0)
            return false;
        const std::vector<StaticObstacle> corridor = motionCorridor(movingTracks(), car, map_, config_.corridor);
        if (!pathEntersCorridor(motion_.segments(), car.pathS, corridor))
            return false;
        // The full corridor (uncertainty included) can close a road; then the light one.
        return planPath(car, corridor, config_.standingPlanTime, segments) ||
               planPath(car, motionCorridor(movingTracks(), car, map_, lightCorridor(config_.corridor)),
                        config_.standingPlanTime, segments);
    }

    ReplanningLoop::CycleState ReplanningLoop::addPhantom(CycleContext &c)
    {
        if (!config_.occlusion)
            return CycleState::Timing;
        // What the sensor cannot see of the path ahead may hold a car coming the other way.
        const std::optional<MovingObstacle> phantom =
            occlusionPhantom(motion_.segments(), c.car.pathS, c.car.t, Eigen::Vector2d(c.car.pose.x, c.car.pose.y),
                             map_, config_.phantom);
        if (phantom)
            predictions_.push_back(std::make_shared<CappedPrediction>(
                std::make_shared<timing::ScriptedObstaclePrediction>(*phantom), c.car.t, config_.uncertaintyInflation));
        c.report.phantom = phantom.has_value();
        return CycleState::Timing;
    }

    ReplanningLoop::CycleState ReplanningLoop::timeRemainingPath(CycleContext &c)
    {
        c.timed = timeRemaining(motion_.segments(), c.car, c.next);
        const bool waiting = !c.timed || c.next.stateAt(c.car.t + CREEP_LOOKAHEAD).pathS < c.car.pathS + CREEP_PROGRESS;
        if (c.report.phantom && waiting)
            c.timed = creepPastPhantom(c) || c.timed;
        // The replan timer runs while timing fails.
        if (c.timed)
            failingSince_ = -1.0;
        else if (failingSince_ < 0.0)
            failingSince_ = c.car.t;
        return c.timed ? CycleState::CollectingReplan : CycleState::AssessingStop;
    }

    bool ReplanningLoop::creepPastPhantom(CycleContext &c)
    {
        // Waiting for the phantom (or no safe timing at all) where the view is blocked: the phantom
        // comes back every cycle until the car sees more, so the car creeps a little forward when
        // that short move and the stop after it are safe.
        PlannedMotion creep;
        if (!timeRemaining(motion_.segments(), c.car, creep, c.car.pathS + config_.creepDistance) ||
            !motionClear(creep, c.car.t))
            return false;
        c.next = std::move(creep);
        c.crept = true;
        return true;
    }

    ReplanningLoop::CycleState ReplanningLoop::assessStop(CycleContext &c)
    {
        // Standing is not automatically safe: when no safe timing exists and braking to a stop here is
        // not clear either (a track is predicted to sweep this place), the loop escapes: replans at
        // once with a larger budget and takes the motion with the largest predicted clearance.
        // Only moving tracks count as sweeping: a stopped one's drifting prediction is no reason to
        // leave (the replan treats it as static and goes round it).
        c.brake = motion_.braking(c.car, map_.vehicle.maxAccel);
        c.threats = movingTracks();
        c.brakeContact = predictedContact(c.brake, c.car.t, c.threats);
        c.escaping = c.brakeContact.clearance <= 0.0;
        if (c.escaping)
            c.keepContact = predictedContact(motion_, c.car.t, c.threats);
        return CycleState::CollectingReplan;
    }

    ReplanningLoop::CycleState ReplanningLoop::collectReplan(CycleContext &c)
    {
        // A path replan launched earlier ran in the background; it is collected from its due time on.
        const bool due = pending_.valid() && c.car.t + 1e-9 >= pendingDue_;
        return due ? CycleState::AdoptingReplan : CycleState::Scheduling;
    }

    ReplanningLoop::CycleState ReplanningLoop::adoptReplan(CycleContext &c)
    {
        // Waiting for it is not this cycle's work: it is planning time between the cycles (replanMs).
        const auto w0 = std::chrono::steady_clock::now();
        const ReplanResult r = pending_.get();
        c.start += std::chrono::steady_clock::now() - w0;
        c.report.replanCollected = true;
        c.report.replanMs = r.ms;
        c.report.replanCpuMs = r.cpuMs;
        PlannedMotion candidate;
        bool escape = false;
        const std::string how = adoption(r, c, candidate, escape);
        if (how.empty())
        {
            recordFailedReplan(c);
            return CycleState::Scheduling;
        }
        if (map_.vehicle.maxReverseSpeed > 0.0)
        {
            // What was driven, for a back-out along it later.
            const std::vector<CurveSegment> driven = withTrail(trail_, motion_.segments());
            trail_ = pathPiece(driven, c.car.pathS - MAX_BACK_OUT, c.car.pathS);
        }
        paths_.push_back(r.segments);
        motion_ = std::move(candidate);
        backOut_ = BackOutBase();
        backOutStopS_ = -HUGE_VAL;
        failingSince_ = -1.0;
        failedReplans_ = 0;
        corridorBackoff_ = config_.replanRetry;
        nextCorridorAttempt_ = c.car.t + config_.replanTimer;
        c.report.escape = escape;
        c.report.outcome = escape ? CycleOutcome::Escaping : CycleOutcome::Replanned;
        c.report.reason = how;
        return CycleState::Done;
    }

    std::string ReplanningLoop::adoption(const ReplanResult &r, const CycleContext &c, PlannedMotion &out,
                                         bool &escape) const
    {
        // It joins when it starts where the car is now, as planned (the motion did not change since
        // its launch): the same pose up to rounding. A car that crept even 0.4 um since would jump back
        // onto the path's start, its heading by more than its curvature allows over that distance. The
        // planner's path starts within ~1 mm of the requested pose.
        const CarState &car = c.car;
        const bool joins = std::hypot(car.pose.x - pendingStart_.pose.x, car.pose.y - pendingStart_.pose.y) < 1e-9;
        if (!r.found || !joins ||
            !(std::hypot(r.segments.front().start.pose.x - car.pose.x, r.segments.front().start.pose.y - car.pose.y) <
              0.01))
            return {};
        CarState start = car;
        start.pathS = r.segments.front().start.s;
        if (r.refugeS < HUGE_VAL)
        {
            const std::string how = refugeAdoption(r, c, start, out);
            escape = !how.empty();
            return how;
        }
        // Timed safely, and either the current path has no safe timing or the new one arrives clearly
        // earlier (a slower detour is not taken).
        if (timeRemaining(r.segments, start, out) &&
            (!c.timed || out.endTime() < c.next.endTime() - config_.replanGain))
            return c.timed ? "a new path that arrives earlier" : "a new path, timed clear of the predictions";
        if (c.timed)
            return {};
        // With no safe timing on either path, the new one is still taken for its first
        // partialReplanDistance, stopping there, when that and standing there are safe: it gets the
        // car out of a place where standing is not (Bypass: the oncoming car's line).
        if (timeRemaining(r.segments, start, out, start.pathS + config_.partialReplanDistance) &&
            motionClear(out, car.t))
            return "the first part of a new path, then a stop: neither path has a safe timing";
        escape = c.escaping && bestEscape(r.segments, start, c.threats, standingContact(c), out);
        return escape ? "escaping: standing here is in a track's predicted sweep; the new path's motion is clearer"
                      : std::string();
    }

    std::string ReplanningLoop::refugeAdoption(const ReplanResult &r, const CycleContext &c, const CarState &start,
                                               PlannedMotion &out) const
    {
        // Driven to the refuge and stopped there; not taken when the current path has a safe timing again.
        if (c.timed)
            return {};
        if (timeRemaining(r.segments, start, out, r.refugeS) && motionClear(out, c.car.t))
            return "pulling aside: driving to a refuge and standing there is timed clear of the predictions";
        PlannedMotion candidate;
        if (!c.escaping || !timeRemaining(r.segments, start, candidate, r.refugeS, true) ||
            !clearer(predictedContact(candidate, c.car.t, c.threats, candidate.endTime()), standingContact(c)))
            return {};
        out = std::move(candidate);
        return "escaping: standing here is in a track's predicted sweep; pulling aside to a refuge is clearer";
    }

    void ReplanningLoop::recordFailedReplan(const CycleContext &c)
    {
        // A failed replan restarts the timer; a corridor-triggered one backs off.
        ++failedReplans_;
        if (!c.timed)
            failingSince_ = c.car.t;
        nextCorridorAttempt_ = c.car.t + corridorBackoff_;
        corridorBackoff_ = std::min(2.0 * corridorBackoff_, config_.replanBackoffMax);
    }

    ReplanningLoop::CycleState ReplanningLoop::schedule(CycleContext &c)
    {
        // A replan is launched when the timer runs out (timing kept failing), when the path runs into
        // the corridor of a moving track (it will meet that track; failed attempts back off) or when
        // escaping.
        if (config_.corridor.horizon > 0.0)
            c.corridor = motionCorridor(movingTracks(), c.car, map_, config_.corridor);
        const double t = c.car.t;
        const bool timerDue = !c.timed && t - failingSince_ >= config_.replanTimer - 1e-9;
        const bool corridorDue =
            t + 1e-9 >= nextCorridorAttempt_ && pathEntersCorridor(motion_.segments(), c.car.pathS, c.corridor);
        if (c.escaping)
            c.launch = LaunchCause::Escape;
        else if (timerDue)
            c.launch = LaunchCause::Timer;
        else if (corridorDue)
            c.launch = LaunchCause::Corridor;
        return CycleState::ChoosingFallback;
    }

    ReplanningLoop::CycleState ReplanningLoop::chooseFallback(CycleContext &c)
    {
        if (c.timed)
            return CycleState::Driving;
        if (motionClear(motion_, c.car.t))
            return CycleState::Keeping;
        // Backing away along the path the car came (or further) is clearer than braking here or going on.
        if (c.escaping && backOut(c))
            return CycleState::BackingOut;
        // A back-out under way is driven to its stop while its next keepHorizon is clear: judged every
        // cycle over the whole horizon, predictions that drift metres sideways would stop and restart it.
        if (backingOut(c.car) && nearTermClear(motion_, c.car.t))
            return CycleState::ContinuingEscape;
        // An escape under way: braking would stop it in the way.
        if (c.escaping && clearer(c.keepContact, c.brakeContact))
            return CycleState::ContinuingEscape;
        return CycleState::Braking;
    }

    bool ReplanningLoop::backOut(CycleContext &c) const
    {
        // With reversing allowed, a car that drives (or stands) forward may stop and back along the
        // forward stretch it came, to a few stop points; the path then comes forward again the same way
        // and goes on as before, so the next cycles' timing takes it on once the way is clear. A car
        // with a back-out under way (still braking to its pivot, backing, or standing at its end) may
        // back out further the same way, along the same path: a back-out of the back-out's own path
        // would drive to the pivot and back twice.
        if (!(map_.vehicle.maxReverseSpeed > 0.0) || motion_.segments().empty())
            return false;
        const double s = c.car.pathS;
        if (!backOut_.segments.empty() && s <= backOutStopS_ + CUSP_SNAP)
            return longestClearBackOut(backOut_, backOutStopS_ - backOut_.pivot + MIN_BACK_OUT, c);
        if (c.car.v < 0.0 || reversedAt(motion_.segments(), s + CUSP_SNAP))
            return false;
        // The way the car came: the path since its start, and before it what was driven of earlier paths.
        BackOutBase base;
        base.segments = withTrail(trail_, motion_.segments());
        const std::vector<CurveSegment> &segments = base.segments;
        const double amax = map_.vehicle.maxAccel;
        const double brakeTo = c.car.v > 0.0 ? s + c.car.v * c.car.v / (2.0 * amax) + BACK_OUT_STOP_MARGIN : s;
        base.pivot = std::min(nextCuspOrEnd(segments, s), brakeTo);
        base.from = std::max(lastCuspAtOrBefore(segments, s), base.pivot - MAX_BACK_OUT);
        return longestClearBackOut(base, MIN_BACK_OUT, c);
    }

    bool ReplanningLoop::longestClearBackOut(const BackOutBase &base, double minBack, CycleContext &c) const
    {
        // Longest first: the farthest from what comes is taken when it is clearer than braking. Each is
        // timed without obstacles (no safe timing exists) and judged over its whole motion, to its stop.
        const std::vector<CurveSegment> &segments = base.segments;
        const double pathEnd = segments.back().start.s + segments.back().curve.length();
        for (const double fraction : BACK_OUT_FRACTIONS)
        {
            const double back = fraction * (base.pivot - base.from);
            if (back < minBack)
                break;
            const std::vector<CurveSegment> path =
                joinStretches({pathPiece(segments, segments.front().start.s, base.pivot),
                               drivenOpposite(pathPiece(segments, base.pivot - back, base.pivot)),
                               pathPiece(segments, base.pivot - back, pathEnd)});
            PlannedMotion candidate;
            if (!timeRemaining(path, c.car, candidate, base.pivot + back, true) ||
                !clearer(predictedContact(candidate, c.car.t, c.threats, candidate.endTime()), standingContact(c)))
                continue;
            c.next = std::move(candidate);
            c.backOut = base;
            return true;
        }
        return false;
    }

    ReplanningLoop::CycleState ReplanningLoop::backAway(CycleContext &c)
    {
        paths_.push_back(c.next.segments());
        motion_ = std::move(c.next);
        backOut_ = std::move(c.backOut);
        trail_.clear(); // the back-out's path begins with it
        backOutStopS_ = motion_.knots().back().s;
        c.report.escape = true;
        c.report.outcome = CycleOutcome::Escaping;
        c.report.reason = "escaping: standing here is in a track's predicted sweep; backing away along the path "
                          "it came is clearer";
        return launchOrDone(c);
    }

    ReplanningLoop::CycleState ReplanningLoop::drive(CycleContext &c)
    {
        motion_ = std::move(c.next);
        c.report.outcome = CycleOutcome::Timed;
        c.report.reason = c.crept ? "creeping ahead to see past the occlusion, then a stop"
                                  : "the remaining path is timed clear of the predictions";
        return launchOrDone(c);
    }

    ReplanningLoop::CycleState ReplanningLoop::keep(CycleContext &c)
    {
        c.report.outcome = CycleOutcome::Kept;
        c.report.reason = "no safe timing; the last trajectory is still clear of the predictions";
        return launchOrDone(c);
    }

    ReplanningLoop::CycleState ReplanningLoop::continueEscape(CycleContext &c)
    {
        c.report.outcome = CycleOutcome::Escaping;
        c.report.reason = backingOut(c.car) ? "escaping: backing out to its stop, the next seconds of it are clear"
                                            : "escaping: braking would stop inside a track's predicted sweep";
        return launchOrDone(c);
    }

    ReplanningLoop::CycleState ReplanningLoop::brake(CycleContext &c)
    {
        motion_ = std::move(c.brake);
        c.report.outcome = CycleOutcome::Braking;
        c.report.reason = "no safe timing and the last trajectory is not clear: braking to a stop along the path";
        return launchOrDone(c);
    }

    ReplanningLoop::CycleState ReplanningLoop::launchOrDone(CycleContext &c) const
    {
        if (c.launch == LaunchCause::None || pending_.valid())
            return CycleState::Done;
        if (standingThrottled(c))
        {
            c.report.reason += "; waiting: the next replan waits (standingReplanShare)";
            return CycleState::Done;
        }
        return CycleState::LaunchingReplan;
    }

    double ReplanningLoop::standingPlanBudget(const CycleContext &c) const
    {
        return c.escaping ? config_.escapePlanTime : config_.standingPlanTime;
    }

    bool ReplanningLoop::keepsStanding(double t, double duration) const
    {
        const CarState here = motion_.stateAt(t);
        const CarState later = motion_.stateAt(t + duration);
        return std::abs(here.v) <= 0.0 && std::abs(later.v) <= 0.0 && std::abs(later.pathS - here.pathS) < 1e-9;
    }

    bool ReplanningLoop::shareSpent(double t) const
    {
        return waits() && t + 1e-9 < nextStandingLaunch_ && t - wait_.since >= config_.standingGrace - 1e-9;
    }

    bool ReplanningLoop::standingThrottled(const CycleContext &c) const
    {
        const double t = c.car.t;
        if (!shareSpent(t))
            return false;
        // Escaping from a sweep predicted to reach the car soon: not held back, a few times per wait.
        const double soon = t + config_.standingUrgentTime;
        return !(c.escaping && config_.standingUrgentTime > 0.0 &&
                 wait_.urgentReplans < config_.standingUrgentReplans &&
                 predictedClearance(motion_, t, c.threats, 0.0, soon, soon) <= 0.0);
    }

    ReplanningLoop::CycleState ReplanningLoop::launch(CycleContext &c)
    {
        c.report.replanAttempted = true;
        c.report.reason += c.launch == LaunchCause::Escape  ? "; replanning: a way out"
                           : c.launch == LaunchCause::Timer ? "; replanning: the replan timer ran out"
                                                            : "; replanning: the path enters a moving track's corridor";
        // Every other attempt after a failure: the light corridor (see the drive-off check).
        if (failedReplans_ % 2 == 1 && config_.corridor.horizon > 0.0)
            c.corridor = motionCorridor(movingTracks(), c.car, map_, lightCorridor(config_.corridor));
        const double t = c.car.t;
        const double standingTime = standingPlanBudget(c);
        double budget = config_.replanPlanTime;
        // Standing: time to plan, from the standing pose; else from where this cycle's motion puts the car
        // at the next cycle, when it is collected.
        const bool standing = keepsStanding(t, standingTime + config_.cycle);
        if (standing)
            budget = standingTime;
        const CarState from = motion_.stateAt(standing ? t : t + config_.cycle);
        const Scenario problem = replanProblem(from, c.corridor);
        std::optional<Pose2> refuge;
        if (c.launch == LaunchCause::Escape && config_.escapeRefuges && escapeLaunches_ % 2 == 1)
            refuge = bestRefuge(from, problem, c.threats, standingContact(c));
        if (c.launch == LaunchCause::Escape)
            ++escapeLaunches_;
        if (refuge)
            c.report.reason += ", by way of a refuge beside it";
        launchReplan(from, problem, t, budget, refuge);
        c.report.replanBudget = budget;
        if (shareSpent(t))
            ++wait_.urgentReplans;
        // A car that waits plans within standingReplanShare of a core, whichever the budget.
        if (waits())
            nextStandingLaunch_ = t + budget / config_.standingReplanShare;
        return CycleState::Done;
    }
} // namespace lastmile::replanning
