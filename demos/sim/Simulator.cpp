#include "sim/Simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"
#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/TimingPlanner.h"
#include "sim/Detector.h"

namespace lastmile::sim
{
    namespace
    {
        /** Exact distance between the car rectangle and an obstacle's true footprint (0: touching or overlapping). */
        double footprintDistance(const RectangleCorners &car, const MovingObstacle &o, const Pose2 &pose)
        {
            if (o.shape.type == ObstacleShape::Type::Disk)
                return polygonDiskDistance(car, Eigen::Vector2d(pose.x, pose.y), o.shape.radius);
            return polygonPolygonDistance(car, orientedRectangle(pose, o.shape.length, o.shape.width));
        }

        /**
         * Without a first path: the car brakes at max_accel along its start curvature (a circular arc,
         * a straight line at curvature 0) until it stands; a car at rest just stands.
         */
        replanning::CarState emergencyStop(const Scenario &scenario, double t)
        {
            const double v0 = std::clamp(scenario.start.v, 0.0, scenario.vehicle.maxSpeed);
            const double amax = scenario.vehicle.maxAccel, stopTime = v0 / amax;
            const double tau = std::min(t, stopTime);
            const double s = v0 * tau - 0.5 * amax * tau * tau;
            const double k =
                std::clamp(scenario.start.kappa, -scenario.vehicle.maxCurvature, scenario.vehicle.maxCurvature);
            replanning::CarState car;
            car.t = t;
            car.kappa = k;
            car.pathS = s;
            car.v = t < stopTime ? v0 - amax * t : 0.0;
            car.a = t < stopTime ? -amax : 0.0;
            car.pose = scenario.start.pose;
            if (s > 0.0) // the arc as a curve of constant curvature, as far as the car gets
            {
                PathNode from;
                from.pose = scenario.start.pose;
                from.kappa = k;
                car.pose = advanceAlongCurve(from, CubicCurvatureCurve(k, 0.0, 0.0, 0.0, s), s).pose;
            }
            return car;
        }

        /** What the car's localisation reports at \e t: it executes \e trajectory exactly. */
        replanning::EgoState localisation(const replanning::PlannedMotion &trajectory, double t)
        {
            const replanning::CarState car = trajectory.stateAt(t);
            return {car.t, car.pose, car.kappa, car.v, car.a};
        }

        /** Each stretch of one direction driven from rest (the first from \e v0) to rest at its direction's
            limit and max_accel, with the timing's dwell at every cusp between them. */
        double obstacleFreeTime(const std::vector<CurveSegment> &path, double v0, const VehicleParams &veh)
        {
            const std::vector<std::vector<CurveSegment>> stretches = splitAtCusps(path);
            double time = timing::DEFAULT_CUSP_DWELL * static_cast<double>(stretches.size() - 1);
            for (std::size_t k = 0; k < stretches.size(); ++k)
            {
                const bool reverse = stretches[k].front().start.reverse;
                time += timing::minimumTraversalTime(
                    totalLength(stretches[k]), k == 0 ? v0 : 0.0,
                    timing::MotionLimits{reverse ? veh.maxReverseSpeed : veh.maxSpeed, veh.maxAccel});
            }
            return time;
        }

        double percentile(std::vector<double> v, double q)
        {
            if (v.empty())
                return 0.0;
            std::sort(v.begin(), v.end());
            const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
            return v[std::min(i, v.size() - 1)];
        }
    } // namespace

    std::string SimulationConfig::validate() const
    {
        if (std::string why = ReplanningConfig::validate(); !why.empty())
            return why;
        if (!(simulationStep > 0.0) || simulationStep > 0.01 + 1e-12)
            return "simulationStep must be in (0, 0.01] s";
        const double ratio = cycle / simulationStep;
        if (std::abs(ratio - std::round(ratio)) > 1e-9)
            return "simulationStep must divide cycle";
        if (!(missProbability >= 0.0 && missProbability < 1.0))
            return "missProbability must be in [0, 1)";
        if (!(noiseScale >= 0.0) || !std::isfinite(noiseScale))
            return "noiseScale must be finite and >= 0";
        if (!planner)
            return "planner must be set";
        return {};
    }

    replanning::ReplanningConfig SimulationConfig::loopConfig(const Scenario &scenario) const
    {
        replanning::ReplanningConfig loop = *this;
        SensingConfig sensing = scenario.sensing;
        sensing.positionNoiseStd *= noiseScale;
        loop.tracker.measurementStd = timing::TrackerConfig::fromSensing(sensing).measurementStd;
        return loop;
    }

    std::string simulatorLimitProblem(const Scenario &scenario)
    {
        const struct
        {
            const char *key;
            double value, limit;
            const char *unit;
        } limits[] = {{"sensing.rate_hz", scenario.sensing.rateHz, MAX_SENSING_RATE_HZ, "Hz"},
                      {"time_limit", scenario.timeLimit, MAX_TIME_LIMIT_S, "s"},
                      {"vehicle.max_speed", scenario.vehicle.maxSpeed, MAX_SIMULATED_SPEED, "m/s"}};
        char text[160];
        for (const auto &l : limits)
        {
            if (!(l.value > 0.0)) // the parser rejects these; a scenario built in code may not
                std::snprintf(text, sizeof text, "%s: %g %s is not positive", l.key, l.value, l.unit);
            else if (!(l.value <= l.limit))
                std::snprintf(text, sizeof text, "%s: %g %s is above the simulator's %g %s", l.key, l.value, l.unit,
                              l.limit, l.unit);
            else
                continue;
            return text;
        }
        return {};
    }

    double simulationStepFor(const SimulationConfig &config, double maxSpeed)
    {
        const long steps =
            std::max(std::lround(config.cycle / config.simulationStep),
                     // 10 % below the rule's distance, so that rounding never reaches it
                     static_cast<long>(std::ceil(maxSpeed * config.cycle / (0.9 * MAX_ROW_DISTANCE_M) - 1e-9)));
        return config.cycle / static_cast<double>(steps);
    }

    namespace
    {
        /** The car stood throughout trace rows \e r0 to \e r1: at rest at both, no distance driven between. */
        bool stoodBetween(const Trajectory &trace, std::size_t r0, std::size_t r1)
        {
            return std::abs(trace[r0].v) <= 0.0 && std::abs(trace[r1].v) <= 0.0 && trace[r1].s - trace[r0].s <= 1e-9;
        }
    } // namespace

    void accountStanding(const std::vector<std::size_t> &cycleRows, SimulationResult &res)
    {
        // A replan runs from its launch to its collection (at most one at a time); its CPU counts for
        // standing when the cycle that launched it stood.
        bool pendingStood = false;
        for (std::size_t k = 0; k < res.cycles.size(); ++k)
        {
            const replanning::CycleReport &c = res.cycles[k];
            const std::size_t r0 = cycleRows[k];
            const std::size_t r1 = k + 1 < cycleRows.size() ? cycleRows[k + 1] : res.trace.size() - 1;
            const bool stood = r1 > r0 && stoodBetween(res.trace, r0, r1);
            if (c.replanCollected && pendingStood)
                res.standingCpuSeconds += 1e-3 * c.replanCpuMs;
            if (c.replanAttempted)
                pendingStood = stood;
            if (!stood)
                continue;
            res.standingTime += res.trace[r1].t - res.trace[r0].t;
            res.standingCpuSeconds += 1e-3 * c.cpuMs;
            res.standingBudgetSeconds += c.replanBudget;
        }
    }

    SimulationResult simulate(const Scenario &scenario, const SimulationConfig &config, std::uint64_t seed)
    {
        const std::string why = config.validate();
        if (!why.empty())
            throw std::invalid_argument("closed-loop config: " + why);
        const std::string limit = simulatorLimitProblem(scenario);
        if (!limit.empty())
            throw std::invalid_argument(limit);
        SimulationResult res;
        res.seed = seed;
        const double inf = std::numeric_limits<double>::infinity();
        res.minClearanceMoving = inf;
        res.minClearanceStatic = inf;

        replanning::ReplanningLoop loop(scenario, config.loopConfig(scenario), seed, config.planner);
        res.planned = loop.initialize();
        res.initialFailure = loop.initialFailure();
        res.initialPlanningMs = loop.initialPlanningMs();

        DetectorConfig sensorConfig;
        sensorConfig.positionNoiseStd = scenario.sensing.positionNoiseStd * config.noiseScale;
        sensorConfig.missProbability = config.missProbability;
        Detector sensor(scenario.movingObstacles, sensorConfig);
        if (config.occlusion)
            sensor.setOccluders(scenario.staticObstacles);
        std::mt19937_64 rng(seed);

        const VehicleParams &veh = scenario.vehicle;
        const double dt = simulationStepFor(config, veh.topSpeed());
        const long stepsPerCycle = std::lround(config.cycle / dt);
        const long lastStep = static_cast<long>(std::floor(scenario.timeLimit / dt + 1e-9));
        const double scanPeriod = 1.0 / scenario.sensing.rateHz;
        long nextScan = 0;
        double drivenS = 0.0, lastPathS = 0.0;
        int pathsSeen = 0;
        std::vector<double> cycleMs;
        std::vector<std::size_t> cycleRows; ///< the trace row of each cycle's step

        for (long step = 0; step <= lastStep; ++step)
        {
            const double t = static_cast<double>(step) * dt;
            if (res.planned && step % stepsPerCycle == 0)
            {
                std::vector<timing::DetectionScan> scans;
                for (double ts = static_cast<double>(nextScan) * scanPeriod; ts <= t + 1e-9;
                     ts = static_cast<double>(++nextScan) * scanPeriod)
                {
                    const replanning::CarState at = loop.trajectory().stateAt(ts);
                    scans.push_back(sensor.detect(ts, rng, Eigen::Vector2d(at.pose.x, at.pose.y)));
                }
                res.cycles.push_back(loop.cycle(localisation(loop.trajectory(), t), scans));
                cycleRows.push_back(res.trace.size());
                cycleMs.push_back(res.cycles.back().planningMs);
            }

            replanning::CarState car;
            if (res.planned)
            {
                car = loop.trajectory().stateAt(t);
                if (static_cast<int>(loop.paths().size()) != pathsSeen)
                {
                    // A new path starts at the car: arc length restarts there.
                    pathsSeen = static_cast<int>(loop.paths().size());
                    lastPathS = car.pathS;
                }
                // Never less than the displacement since the last row: a new path joins the old one
                // within the planner's ~1 mm, and the step in which it takes over is driven too.
                const double chord = res.trace.empty()
                                         ? 0.0
                                         : std::hypot(car.pose.x - res.trace.back().x, car.pose.y - res.trace.back().y);
                drivenS += std::max({0.0, car.pathS - lastPathS, chord});
                lastPathS = car.pathS;
            }
            else
            {
                car = emergencyStop(scenario, t);
                drivenS = car.pathS;
            }

            TrajectorySample row;
            row.t = t;
            row.x = car.pose.x;
            row.y = car.pose.y;
            row.theta = normalizeAngle(car.pose.theta);
            row.kappa = std::clamp(car.kappa, -veh.maxCurvature, veh.maxCurvature);
            row.s = drivenS;
            row.v = car.v;
            // The motion's acceleration comes from speed differences over its knots; over the last
            // few micrometres of a stop that rounding reaches ~5e-6 relative beyond max_accel (the driven
            // speeds never do). Within 1e-4 it is reported at the limit; a larger excess is kept.
            row.a = std::abs(car.a) > veh.maxAccel && std::abs(car.a) <= veh.maxAccel * (1.0 + 1e-4)
                        ? std::copysign(veh.maxAccel, car.a)
                        : car.a;
            res.trace.push_back(row);

            const RectangleCorners rect = orientedRectangle(car.pose, veh.length, veh.width);
            for (const MovingObstacle &o : scenario.movingObstacles)
            {
                const Pose2 pose = o.trajectory.poseAt(t);
                res.obstacles.push_back({t, o.id, pose});
                const double d = footprintDistance(rect, o, pose);
                res.minClearanceMoving = std::min(res.minClearanceMoving, d);
                if (d <= 0.0 && !res.collided)
                {
                    res.collided = true;
                    res.collisionTime = t;
                }
            }
            const double ds = rectangleStaticClearance(rect, scenario, 10.0);
            res.minClearanceStatic = std::min(res.minClearanceStatic, ds);
            if (ds <= 0.0 && !res.collided)
            {
                res.collided = true;
                res.collisionTime = t;
            }
            res.totalTime = t;
            if (res.collided || (!res.planned && car.v <= 0.0))
                break;
            const double toGoal = std::hypot(car.pose.x - scenario.goal.pose.x, car.pose.y - scenario.goal.pose.y);
            const double turn = std::abs(angleDifference(car.pose.theta, scenario.goal.pose.theta));
            if (toGoal <= scenario.goal.positionTolerance && turn <= scenario.goal.headingTolerance &&
                std::abs(car.v) <= 1e-9 && t >= loop.trajectory().endTime())
            {
                res.reachedGoal = true;
                break;
            }
        }
        res.stopped = std::abs(res.trace.back().v) <= 1e-6;
        res.pathLength = drivenS;
        res.minClearance = std::min(res.minClearanceMoving, res.minClearanceStatic);
        res.replans = loop.replans() < 0 ? 0 : loop.replans();
        res.planningMsMax = cycleMs.empty() ? 0.0 : *std::max_element(cycleMs.begin(), cycleMs.end());
        res.planningMsP99 = percentile(cycleMs, 0.99);
        accountStanding(cycleRows, res);
        res.paths = loop.paths();
        res.collidedWhileMoving = res.collided && movedWithin(res.trace, res.collisionTime, MOVING_WINDOW_S);
        if (!res.paths.empty() && !res.paths.front().empty())
            res.obstacleFreeTime = obstacleFreeTime(res.paths.front(), scenario.start.v, veh);
        return res;
    }

    bool movedWithin(const Trajectory &trace, double t, double window)
    {
        const auto sAt = [&trace](double time)
        {
            const auto after = std::lower_bound(trace.begin(), trace.end(), time,
                                                [](const TrajectorySample &r, double x) { return r.t < x; });
            if (after == trace.begin())
                return trace.front().s;
            if (after == trace.end())
                return trace.back().s;
            const TrajectorySample &a = *(after - 1), &b = *after;
            return a.s + (b.s - a.s) * (time - a.t) / (b.t - a.t);
        };
        return !trace.empty() && sAt(t) - sAt(t - window) > 1e-3;
    }
} // namespace lastmile::sim
