#include "lastmile/timing/TimingPlanner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/TimingVerifier.h"

namespace lastmile::timing
{
    const char *toString(TimingStatus status)
    {
        switch (status)
        {
        case TimingStatus::Optimal:
            return "optimal";
        case TimingStatus::FeasibleFallback:
            return "feasible_fallback";
        case TimingStatus::NoSafeTiming:
            return "no_safe_timing";
        case TimingStatus::InvalidInput:
            return "invalid_input";
        }
        return "unknown";
    }

    TimingPlanner::TimingPlanner(const VehicleParams &vehicle, const TimingOptions &options)
        : vehicle_(vehicle), options_(options)
    {
        try
        {
            footprint_.emplace(vehicle.length, vehicle.width);
        }
        catch (const std::invalid_argument &)
        {
            footprint_.reset(); // reported by plan() as InvalidInput
        }
    }

    SafeIntervalCalculator TimingPlanner::safeIntervalCalculator(double startTime) const
    {
        SafeIntervalOptions o;
        o.horizonStart = startTime;
        o.horizonEnd = startTime + options_.horizon;
        o.sweepInflation = options_.sweepInflation;
        o.curvatureBound = options_.curvatureBound >= 0.0 ? options_.curvatureBound : vehicle_.maxCurvature;
        o.bisectionTolerance = options_.bisectionTolerance;
        return SafeIntervalCalculator(footprint_ ? *footprint_ : CircleFootprint(1.0, 1.0), o);
    }

    std::string TimingPlanner::validate(const GeometricPath &path, const StartMotion &start,
                                        const ObstacleList &obstacles) const
    {
        if (!footprint_)
            return "vehicle length and width must be positive and finite";
        auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
        if (!positive(vehicle_.maxSpeed))
            return "vehicle max speed must be positive and finite";
        if (!positive(vehicle_.maxAccel))
            return "vehicle max acceleration must be positive and finite";
        if (!(vehicle_.maxCurvature >= 0.0))
            return "vehicle max curvature must be >= 0";
        if (!positive(options_.horizon))
            return "horizon must be positive and finite";
        if (!positive(options_.sweepInflation) || !positive(options_.bisectionTolerance))
            return "sweep inflation and bisection tolerance must be positive and finite";
        if (!(options_.accelerationWeightScale >= 0.0) || !std::isfinite(options_.accelerationWeightScale))
            return "acceleration weight scale must be finite and >= 0";
        if (!positive(options_.sampleTimeStep) || !positive(options_.sampleDistanceStep))
            return "sampling steps must be positive and finite";
        const std::string pathError = validatePath(path);
        if (!pathError.empty())
            return pathError;
        if (!std::isfinite(start.time) || !std::isfinite(start.speed) || !std::isfinite(start.acceleration))
            return "start time, speed and acceleration must be finite";
        if (start.speed < 0.0 || start.speed > vehicle_.maxSpeed)
            return "start speed must lie in [0, max speed]";
        if (std::abs(start.acceleration) > vehicle_.maxAccel)
            return "start acceleration exceeds the acceleration limit";
        for (std::size_t k = 0; k < obstacles.size(); ++k)
            if (!obstacles[k])
                return "obstacle " + std::to_string(k) + " is null";
        return {};
    }

    std::string TimingPlanner::buildProblem(const GeometricPath &path, const StartMotion &start,
                                            const ObstacleList &obstacles, const PathGeometry &geometry,
                                            TimingProblemData &data) const
    {
        std::string error = validate(path, start, obstacles);
        if (!error.empty())
            return error;
        data = TimingProblemData();
        data.startTime = start.time;
        data.startSpeed = start.speed;
        data.horizonEnd = start.time + options_.horizon;
        data.limits = {vehicle_.maxSpeed, vehicle_.maxAccel};
        data.accelerationWeightScale = options_.accelerationWeightScale;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
            data.segmentLengths.push_back(path[i + 1].s - path[i].s);
        data.minimumTime = minimumTraversalTime(path.back().s - path.front().s, start.speed, data.limits);
        data.segmentSafe = safeIntervalCalculator(start.time).segmentSafeIntervals(path, geometry, obstacles);
        return {};
    }

    TimingResult TimingPlanner::plan(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles,
                                     const PathGeometry &geometry) const
    {
        TimingResult result;
        TimingProblemData data;
        const std::string error = buildProblem(path, start, obstacles, geometry, data);
        if (!error.empty())
        {
            result.status = TimingStatus::InvalidInput;
            result.message = error;
            return result;
        }
        const std::size_t n = path.size();
        result.minimumTime = data.minimumTime;
        result.segmentSafeIntervals = data.segmentSafe;
        if (options_.nodeIntervals) // picture-only data: the constraints are the segment intervals
            result.nodeSafeIntervals = safeIntervalCalculator(start.time).nodeSafeIntervals(path, obstacles);
        if (!std::isfinite(data.minimumTime))
        {
            result.status = TimingStatus::NoSafeTiming;
            result.blockingNode = static_cast<int>(n - 1);
            result.message = "the car cannot stop at the goal from its start speed within the path length";
            return result;
        }
        if (data.startTime + data.minimumTime > data.horizonEnd)
        {
            result.status = TimingStatus::NoSafeTiming;
            result.blockingNode = static_cast<int>(n - 1);
            result.message = "the goal cannot be reached within the horizon even without obstacles";
            return result;
        }

        const LayeredIntervalSearch search(options_.search);
        const IntervalSearchResult found = search.search(data);
        if (!found.found)
        {
            result.status = TimingStatus::NoSafeTiming;
            result.blockingNode = found.blockingNode;
            result.message = found.blockingNode == 0 ? "the start pose is in collision at the start time"
                                                     : "no safe, dynamically feasible timing reaches node " +
                                                           std::to_string(found.blockingNode) + " within the horizon";
            return result;
        }
        result.searchTimestamps = found.t;
        result.searchSpeeds = found.v;
        result.searchCost = timingCost(data, found.t, found.v);
        result.intervalSequence = found.sequence;

        // The search's timing is verified only when it is returned (the optimised one, when accepted, is
        // verified on its own), which saves one full check per plan().
        std::string fallbackReason = "optimisation disabled: layered-search timing";
        if (options_.optimize)
        {
            const TimingOptimizer optimizer(options_.optimizer);
            const OptimizationOutcome opt =
                optimizer.optimize(data, boundsForSequence(data, found.sequence), found.t, found.v);
            result.outerIterations = opt.outerIterations;
            result.ceresIterations = opt.ceresIterations;
            const TimingCheck check = verifyTiming(data, opt.t, opt.v);
            const double cost = timingCost(data, opt.t, opt.v);
            if (check.ok && cost < result.searchCost)
            {
                result.status = TimingStatus::Optimal;
                result.timestamps = opt.t;
                result.speeds = opt.v;
                result.cost = cost;
                result.maxViolation = check.maxViolation;
                result.message = opt.converged ? "optimised" : "optimised (iteration limit reached; verified)";
            }
            else
                fallbackReason =
                    check.ok ? "optimiser did not improve on the search; layered-search timing"
                             : "optimiser result failed verification (" + check.reason + "); layered-search timing";
        }
        if (result.status != TimingStatus::Optimal)
        {
            const TimingCheck searchCheck = verifyTiming(data, found.t, found.v);
            if (!searchCheck.ok)
            {
                // Should not happen (the search is feasible by construction); never return a bad timing.
                result.status = TimingStatus::NoSafeTiming;
                result.blockingNode = -1;
                result.message = "internal: the search's timing failed verification: " + searchCheck.reason;
                return result;
            }
            result.status = TimingStatus::FeasibleFallback;
            result.timestamps = found.t;
            result.speeds = found.v;
            result.cost = result.searchCost;
            result.maxViolation = searchCheck.maxViolation;
            result.message = fallbackReason;
        }
        const PathGeometry linear = geometry ? PathGeometry() : linearPathGeometry(path);
        result.trajectory = sampleTrajectory(path, geometry ? geometry : linear, result.timestamps, result.speeds,
                                             options_.sampleTimeStep, options_.sampleDistanceStep);
        return result;
    }

    lastmile::Trajectory sampleTrajectory(const GeometricPath &path, const PathGeometry &geometry,
                                          const std::vector<double> &t, const std::vector<double> &v, double timeStep,
                                          double distanceStep)
    {
        lastmile::Trajectory rows;
        if (path.size() < 2 || t.size() != path.size() || v.size() != path.size())
            return rows;
        const double s0 = path.front().s;
        auto row = [&](double time, double sAbs, double speed, double accel)
        {
            const PathNode node = geometry(sAbs);
            rows.push_back(
                {time, node.pose.x, node.pose.y, normalizeAngle(node.pose.theta), node.kappa, sAbs - s0, speed, accel});
        };
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            const SegmentMotion m{path[i + 1].s - path[i].s, t[i + 1] - t[i], v[i], v[i + 1]};
            // The speed never exceeds the largest control speed, so this many equal time steps keep
            // rows within distanceStep as well as timeStep.
            const double peak = std::max({m.v0, m.v1, m.controlSpeed(), 0.0});
            const double steps = std::max({1.0, std::ceil(m.dt / timeStep), std::ceil(peak * m.dt / distanceStep)});
            const int k = static_cast<int>(std::min(steps, 1e6));
            for (int j = 0; j < k; ++j)
            {
                const double tau = m.dt * j / k;
                row(t[i] + tau, path[i].s + m.distanceAt(tau), m.speedAt(tau), m.accelerationAt(tau));
            }
        }
        const std::size_t last = path.size() - 1;
        const SegmentMotion m{path[last].s - path[last - 1].s, t[last] - t[last - 1], v[last - 1], v[last]};
        row(t[last], path[last].s, v[last], m.endAcceleration());
        return rows;
    }
} // namespace lastmile::timing
