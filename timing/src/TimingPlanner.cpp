#include "lastmile/timing/TimingPlanner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/TimingVerifier.h"

#include "LinearPathNode.h"

namespace lastmile::timing
{
    namespace
    {
        /** Above this many covering circles the swept segments would take minutes and gigabytes. */
        constexpr double MAX_COVER_CIRCLES = 2e6;
        /** Relative slack of the arc-length checks (paths sampled from curves round their s). */
        constexpr double ARC_LENGTH_TOLERANCE = 1e-6;

        /** Whether a segment of arc length \e arc and chord \e chord fits a curve with |kappa| <= \e k. */
        bool arcFitsChord(double arc, double chord, double k)
        {
            // Any curve is at least as long as its chord; with |kappa| <= k it is at most as much longer
            // as a circular arc of curvature k (chord 2 sin(k L / 2) / k, for k L <= 2 pi).
            if (chord > arc * (1.0 + ARC_LENGTH_TOLERANCE) + 1e-9)
                return false;
            if (k * arc >= 2.0 * M_PI)
                return true;
            const double shortest = k > 0.0 ? 2.0 * std::sin(0.5 * k * arc) / k : arc;
            return chord >= shortest * (1.0 - ARC_LENGTH_TOLERANCE) - 1e-9;
        }

        /** An empty string when \e o's prediction over [ta, tb] is usable, else what is wrong with it. */
        std::string validatePrediction(const ObstaclePrediction &o, double ta, double tb)
        {
            std::vector<double> offsets;
            double radius = 0.0;
            o.coveringCircles(offsets, radius);
            if (!std::isfinite(radius) || !(radius > 0.0))
                return "its shape's covering radius is not a positive number";
            for (double d : offsets)
                if (!std::isfinite(d))
                    return "its shape's covering circles are not finite";
            const std::vector<MotionSegment> pieces = o.segments(ta, tb);
            if (pieces.empty())
                return "its prediction has no motion pieces within the horizon";
            for (const MotionSegment &m : pieces)
                if (!std::isfinite(m.t0) || !std::isfinite(m.t1) || !(m.t1 >= m.t0) || !isFinite(m.pose0) ||
                    !isFinite(m.pose1))
                    return "a motion piece has non-finite or backward times or poses";
            for (const double t : {ta, tb})
                if (const double u = o.uncertaintyRadius(t); !(u >= 0.0) || !std::isfinite(u))
                    return "its uncertainty radius is not a finite number >= 0";
            return {};
        }

        /**
         * The obstacle-free minimum time of \e data's problem on \e path: every stretch between rest nodes
         * (the cusps and the goal) at full acceleration under its direction's limit, plus every cusp's dwell
         * (segments' own speed limits left out: a lower bound then).
         */
        double minimumPathTime(const GeometricPath &path, const TimingProblemData &data)
        {
            double total = 0.0, v0 = data.startSpeed;
            std::size_t from = 0; // the stretch's first node
            for (std::size_t k = 1; k < path.size(); ++k)
            {
                if (!data.atRest(k))
                    continue;
                total += minimumTraversalTime(path[k].s - path[from].s, v0,
                                              {data.directionMaxSpeed(from), data.limits.maxAccel});
                total += data.dwell(k);
                from = k;
                v0 = 0.0;
            }
            return total;
        }

        /**
         * The stretch of \e data from node \e a to the rest node \e b alone, in its direction's limit, the car
         * leaving node a at \e departure. After a cusp (a > 0) it stands at node a from \e arrival: segment a's
         * only interval is then the one that holds the arrival (so the standstill is inside it too); empty when
         * that interval ends before the departure.
         */
        TimingProblemData stretchProblem(const TimingProblemData &data, std::size_t a, std::size_t b, double arrival,
                                         double departure)
        {
            TimingProblemData s;
            const auto first = static_cast<std::ptrdiff_t>(a), end = static_cast<std::ptrdiff_t>(b);
            s.segmentLengths.assign(data.segmentLengths.begin() + first, data.segmentLengths.begin() + end);
            s.segmentSafe.assign(data.segmentSafe.begin() + first, data.segmentSafe.begin() + end);
            s.startTime = departure;
            s.startSpeed = a == 0 ? data.startSpeed : 0.0;
            s.horizonEnd = data.horizonEnd;
            s.limits = {data.directionMaxSpeed(a), data.limits.maxAccel};
            if (!data.speedLimits.empty())
                s.speedLimits.assign(data.speedLimits.begin() + first, data.speedLimits.begin() + end);
            double length = 0.0;
            for (double ds : s.segmentLengths)
                length += ds;
            // The whole problem's weights at the margin: w_a as the whole problem's, and w_t so that the
            // stretch's time pull 2 w_t T_k matches the whole one's 2 w_t T at the minimum times
            // (w_t = 1 / (t_min t_min,k)).
            const double stretchMinimum = minimumTraversalTime(length, s.startSpeed, s.limits);
            s.minimumTime = std::sqrt(data.minimumTime * stretchMinimum);
            s.accelerationWeightScale = 1.0; // the stretch's own w_a at scale 1, rescaled to the whole one's
            s.accelerationWeightScale = data.accelerationWeight() / s.accelerationWeight();
            if (a == 0)
                s.startPoseSafe = data.startPoseSafe;
            else
            {
                const int k = findInterval(s.segmentSafe.front(), arrival);
                IntervalList held;
                if (k >= 0 && s.segmentSafe.front()[static_cast<std::size_t>(k)].contains(departure))
                    held.push_back(s.segmentSafe.front()[static_cast<std::size_t>(k)]);
                s.segmentSafe.front() = held;
            }
            return s;
        }

        /** Per segment: the safe interval that holds the timing's start of the segment. */
        std::vector<int> sequenceOf(const TimingProblemData &data, const std::vector<double> &t)
        {
            std::vector<int> sequence(data.nodeCount() - 1);
            for (std::size_t i = 0; i + 1 < data.nodeCount(); ++i)
                sequence[i] = findInterval(data.segmentSafe[i], t[i]);
            return sequence;
        }

        bool hasCusps(const TimingProblemData &data)
        {
            for (std::size_t k = 1; k + 1 < data.nodeCount(); ++k)
                if (data.isCusp(k))
                    return true;
            return false;
        }

        /** sampleTrajectory() for any callable geometry (plan() calls the linear one directly). */
        template <typename Geometry>
        lastmile::Trajectory sampleWith(const GeometricPath &path, const Geometry &geometry,
                                        const std::vector<double> &t, const std::vector<double> &v, double timeStep,
                                        double distanceStep, double startTime, double cuspDwell)
        {
            lastmile::Trajectory rows;
            if (path.size() < 2 || t.size() != path.size() || v.size() != path.size())
                return rows;
            const double s0 = path.front().s;
            auto row = [&](double time, double sAbs, double speed, double accel)
            {
                const PathNode node = geometry(sAbs);
                rows.push_back({time, node.pose.x, node.pose.y, normalizeAngle(node.pose.theta), node.kappa, sAbs - s0,
                                speed, accel});
            };
            // A standstill (the wait at the start pose, a cusp's dwell) has rows as far apart as elsewhere.
            auto standRows = [&](double duration)
            { return static_cast<int>(std::min(std::max(1.0, std::ceil(duration / timeStep)), 1e6)); };
            auto dwell = [&](std::size_t i) { return isCusp(path, i) ? cuspDwell : 0.0; };
            const int waitRows = startTime < t[0] ? standRows(t[0] - startTime) : 0;
            // Rows per segment: the speed never exceeds the largest control speed, so this many equal time
            // steps keep rows within distanceStep as well as timeStep. Counted first to allocate once.
            auto segmentRows = [&](const SegmentMotion &m)
            {
                const double peak = std::max({m.v0, m.v1, m.controlSpeed(), 0.0});
                const double steps = std::max({1.0, std::ceil(m.dt / timeStep), std::ceil(peak * m.dt / distanceStep)});
                return static_cast<int>(std::min(steps, 1e6));
            };
            auto motion = [&](std::size_t i) {
                return SegmentMotion{path[i + 1].s - path[i].s, t[i + 1] - t[i] - dwell(i), v[i], v[i + 1]};
            };
            // v and a are signed: negative speed on a reversed segment (and its acceleration dv/dt); a zero
            // stays +0.
            auto along = [&](std::size_t i, double x) { return path[i].reverse ? -x + 0.0 : x; };
            std::size_t total = static_cast<std::size_t>(waitRows) + 1;
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
                total += static_cast<std::size_t>(segmentRows(motion(i)) + (dwell(i) > 0.0 ? standRows(dwell(i)) : 0));
            rows.reserve(total);
            for (int j = 0; j < waitRows; ++j)
                row(startTime + (t[0] - startTime) * j / waitRows, s0, 0.0, 0.0);
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
            {
                double departure = t[i];
                if (const double d = dwell(i); d > 0.0) // at rest at the cusp: rows at its pose
                {
                    const int w = standRows(d);
                    for (int j = 0; j < w; ++j)
                        row(t[i] + d * j / w, path[i].s, 0.0, 0.0);
                    departure = t[i] + d;
                }
                const SegmentMotion m = motion(i);
                const int k = segmentRows(m);
                for (int j = 0; j < k; ++j)
                {
                    const double tau = m.dt * j / k;
                    row(departure + tau, path[i].s + m.distanceAt(tau), along(i, m.speedAt(tau)),
                        along(i, m.accelerationAt(tau)));
                }
            }
            const std::size_t last = path.size() - 1;
            row(t[last], path[last].s, along(last - 1, v[last]), along(last - 1, motion(last - 1).endAcceleration()));
            return rows;
        }
    } // namespace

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

    double TimingPlanner::curvatureBound() const
    {
        return options_.curvatureBound >= 0.0 ? options_.curvatureBound : vehicle_.maxCurvature;
    }

    SafeIntervalCalculator TimingPlanner::safeIntervalCalculator(double startTime) const
    {
        SafeIntervalOptions o;
        o.horizonStart = startTime;
        o.horizonEnd = startTime + options_.horizon;
        o.sweepInflation = options_.sweepInflation;
        o.curvatureBound = curvatureBound();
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
        if (!(vehicle_.maxCurvature >= 0.0) || !std::isfinite(vehicle_.maxCurvature))
            return "vehicle max curvature must be finite and >= 0";
        if (!(vehicle_.maxReverseSpeed >= 0.0) || !std::isfinite(vehicle_.maxReverseSpeed))
            return "vehicle max reverse speed must be finite and >= 0";
        if (!(options_.cuspDwell >= 0.0) || !std::isfinite(options_.cuspDwell))
            return "cusp dwell must be finite and >= 0";
        if (!std::isfinite(options_.curvatureBound))
            return "curvature bound must be finite (negative: the vehicle's max curvature)";
        if (!positive(options_.horizon))
            return "horizon must be positive and finite";
        if (!positive(options_.sweepInflation) || !positive(options_.bisectionTolerance))
            return "sweep inflation and bisection tolerance must be positive and finite";
        if (!(options_.accelerationWeightScale >= 0.0) || !std::isfinite(options_.accelerationWeightScale))
            return "acceleration weight scale must be finite and >= 0";
        if (!positive(options_.sampleTimeStep) || !positive(options_.sampleDistanceStep))
            return "sampling steps must be positive and finite";
        const std::string optionsError = validateSolverOptions();
        if (!optionsError.empty())
            return optionsError;
        const std::string pathError = validatePath(path);
        if (!pathError.empty())
            return pathError;
        if (vehicle_.maxReverseSpeed == 0.0)
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
                if (path[i].reverse)
                    return "segment " + std::to_string(i) +
                           " is driven backwards (PathNode::reverse), but the vehicle's max reverse speed is 0 "
                           "(forward only)";
        // The positions must agree with the arc lengths: a path whose s steps are shorter than the
        // distances between its nodes would be timed at speeds the car does not drive.
        const double k = curvatureBound();
        const double maxOffset = footprint_->maxAbsOffset();
        double coverCircles = 0.0;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            const double arc = path[i + 1].s - path[i].s;
            const double chord = std::hypot(path[i + 1].pose.x - path[i].pose.x, path[i + 1].pose.y - path[i].pose.y);
            if (!arcFitsChord(arc, chord, k))
                return "segment " + std::to_string(i) + " (nodes " + std::to_string(i) + "-" + std::to_string(i + 1) +
                       "): arc length " + std::to_string(arc) + " m does not fit the distance between the nodes, " +
                       std::to_string(chord) + " m, for a curve with |kappa| <= " + std::to_string(k) + " 1/m";
            coverCircles += std::ceil(arc * (1.0 + maxOffset * k) / (2.0 * options_.sweepInflation)) *
                            static_cast<double>(footprint_->circleCount());
        }
        if (coverCircles > MAX_COVER_CIRCLES)
            return "the path needs " + std::to_string(coverCircles) + " covering circles at sweep inflation " +
                   std::to_string(options_.sweepInflation) + " m (more than " + std::to_string(MAX_COVER_CIRCLES) +
                   "): shorten it or raise the sweep inflation";
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
            if (!(path[i].speedLimit > 0.0))
                return "node " + std::to_string(i) + ": speed limit must be positive (infinite: the vehicle's)";
        if (!std::isfinite(start.time) || !std::isfinite(start.speed) || !std::isfinite(start.acceleration))
            return "start time, speed and acceleration must be finite";
        if (start.speed < 0.0 || start.speed > (path.front().reverse ? vehicle_.maxReverseSpeed : vehicle_.maxSpeed))
            return path.front().reverse ? "start speed must lie in [0, max reverse speed] (the path starts backwards)"
                                        : "start speed must lie in [0, max speed]";
        if (start.speed > path.front().speedLimit)
            return "start speed exceeds the first segment's speed limit (PathNode::speedLimit)";
        if (std::abs(start.acceleration) > vehicle_.maxAccel)
            return "start acceleration exceeds the acceleration limit";
        for (std::size_t j = 0; j < obstacles.size(); ++j)
        {
            if (!obstacles[j])
                return "obstacle " + std::to_string(j) + " is null";
            const std::string obstacleError =
                validatePrediction(*obstacles[j], start.time, start.time + options_.horizon);
            if (!obstacleError.empty())
                return "obstacle " + std::to_string(j) + ": " + obstacleError;
        }
        return {};
    }

    std::string TimingPlanner::validateSolverOptions() const
    {
        const TimingOptimizerOptions &o = options_.optimizer;
        if (o.initialPenalties.empty())
            return "optimizer options: initialPenalties must not be empty";
        for (double rho : o.initialPenalties)
            if (!std::isfinite(rho) || !(rho > 0.0))
                return "optimizer options: initial penalties must be positive and finite";
        const auto margin = [](double m) { return std::isfinite(m) && m >= 0.0 && m < 0.1; };
        if (!margin(o.limitMargin) || !margin(options_.search.limitMargin))
            return "optimizer and search limit margins must lie in [0, 0.1)";
        if (!(o.feasibilityTolerance >= 0.0) || !std::isfinite(o.feasibilityTolerance))
            return "optimizer options: feasibilityTolerance must be finite and >= 0";
        if (!(o.gradientTolerance >= 0.0) || !std::isfinite(o.gradientTolerance))
            return "optimizer options: gradientTolerance must be finite and >= 0";
        if (options_.search.speedLevels < 3)
            return "search options: speedLevels must be at least 3 (rest, cruise and one in between)";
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
        if (std::any_of(path.begin(), path.end() - 1, [](const PathNode &node) { return node.reverse; }))
        {
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
                data.reverse.push_back(path[i].reverse);
            data.maxReverseSpeed = vehicle_.maxReverseSpeed;
            data.cuspDwell = options_.cuspDwell;
        }
        if (std::any_of(path.begin(), path.end() - 1,
                        [](const PathNode &node) { return std::isfinite(node.speedLimit); }))
            for (std::size_t i = 0; i + 1 < path.size(); ++i)
                data.speedLimits.push_back(path[i].speedLimit);
        data.minimumTime = minimumPathTime(path, data);
        // The safe intervals are the expensive part: not built when the goal is out of reach anyway.
        if (std::isfinite(data.minimumTime) && data.startTime + data.minimumTime <= data.horizonEnd)
            data.segmentSafe = safeIntervalCalculator(start.time).segmentSafeIntervals(path, geometry, obstacles);
        else
            data.segmentSafe.assign(path.size() - 1, IntervalList{}); // no safe time: nothing can be timed
        // A car at rest may wait at the start pose for segment 0 to open: its intervals are needed only
        // when segment 0 does open after the start time (the search then offers later departures).
        const IntervalList &first = data.segmentSafe.front();
        if (data.startSpeed == 0.0 && options_.search.waitAtStart &&
            std::any_of(first.begin(), first.end(), [&](const TimeInterval &K) { return K.begin > data.startTime; }))
            data.startPoseSafe = startPoseSafeIntervals(path, start, obstacles);
        return {};
    }

    TimingResult TimingPlanner::plan(const GeometricPath &path, const StartMotion &start, const ObstacleList &obstacles,
                                     const PathGeometry &geometry) const
    {
        // A prediction or geometry of the caller's may throw (a shape rejecting its sizes): reported, not passed on.
        try
        {
            return planChecked(path, start, obstacles, geometry);
        }
        catch (const std::exception &e)
        {
            TimingResult result;
            result.status = TimingStatus::InvalidInput;
            result.message = std::string("an obstacle prediction or the path geometry failed: ") + e.what();
            return result;
        }
    }

    TimingResult TimingPlanner::planChecked(const GeometricPath &path, const StartMotion &start,
                                            const ObstacleList &obstacles, const PathGeometry &geometry) const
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
        result.startTime = result.departureTime = start.time; // (a NaN start time is invalid input: not copied)
        const std::size_t n = path.size();
        result.minimumTime = data.minimumTime;
        // The segment intervals go to the result when it is returned (moved, not copied: data needs them until then).
        auto withIntervals = [&]()
        {
            result.segmentSafeIntervals = std::move(data.segmentSafe);
            return std::move(result);
        };
        if (options_.nodeIntervals) // picture-only data: the constraints are the segment intervals
            result.nodeSafeIntervals = safeIntervalCalculator(start.time).nodeSafeIntervals(path, obstacles);
        if (!std::isfinite(data.minimumTime))
        {
            result.status = TimingStatus::NoSafeTiming;
            std::size_t stop = 1; // the first rest node: the first cusp, or the goal
            while (!data.atRest(stop))
                ++stop;
            result.blockingNode = static_cast<int>(stop);
            result.message = stop + 1 == n
                                 ? "the car cannot stop at the goal from its start speed within the path length"
                                 : "the car cannot stop at the first cusp (node " + std::to_string(stop) +
                                       ") from its start speed within the length before it";
            return withIntervals();
        }
        if (data.startTime + data.minimumTime > data.horizonEnd)
        {
            result.status = TimingStatus::NoSafeTiming;
            result.blockingNode = static_cast<int>(n - 1);
            result.message = "the goal cannot be reached within the horizon even without obstacles";
            return withIntervals();
        }

        const LayeredIntervalSearch search(options_.search);
        IntervalSearchResult found = search.search(data);
        if (!found.found && !data.startPoseSafe.empty())
        {
            // The later departures' arrivals may have displaced (being earlier) one that would have got
            // through: the search without them is the one before the wait existed, so nothing it timed is lost.
            IntervalSearchOptions noWait = options_.search;
            noWait.waitAtStart = false;
            IntervalSearchResult plain = LayeredIntervalSearch(noWait).search(data);
            if (plain.found)
                found = std::move(plain);
        }
        if (!found.found)
        {
            result.status = TimingStatus::NoSafeTiming;
            result.blockingNode = found.blockingNode;
            result.message = found.blockingNode == 0 ? startBlockedMessage(path, start, obstacles, data)
                                                     : "no safe, dynamically feasible timing reaches node " +
                                                           std::to_string(found.blockingNode) + " within the horizon";
            return withIntervals();
        }
        result.searchTimestamps = found.t;
        result.searchSpeeds = found.v;
        result.searchCost = timingCost(data, found.t, found.v);
        result.intervalSequence = found.sequence;

        // A reversing path: the stretch-by-stretch timing, when it verifies and beats the search, is the
        // optimiser's start (and is returned if the joint optimum does not verify or improve on it).
        std::vector<double> stretchT, stretchV;
        double stretchCost = INFINITY;
        if (options_.optimize && hasCusps(data) && timeStretchwise(data, stretchT, stretchV) &&
            verifyTiming(data, stretchT, stretchV).ok)
            stretchCost = timingCost(data, stretchT, stretchV);
        const bool fromStretches = stretchCost < result.searchCost;
        const std::vector<double> &startT = fromStretches ? stretchT : found.t;
        const std::vector<double> &startV = fromStretches ? stretchV : found.v;
        const std::vector<int> startSequence = fromStretches ? sequenceOf(data, stretchT) : found.sequence;
        result.intervalSequence = startSequence;

        // The search's timing is verified only when it is returned (the optimised one, when accepted, is
        // verified on its own), which saves one full check per plan().
        std::string fallbackReason = "optimisation disabled: layered-search timing";
        if (options_.optimize)
        {
            const TimingOptimizer optimizer(options_.optimizer);
            const OptimizationOutcome opt =
                optimizer.optimize(data, boundsForSequence(data, startSequence), startT, startV);
            result.outerIterations = opt.outerIterations;
            result.ceresIterations = opt.ceresIterations;
            const TimingCheck check = verifyTiming(data, opt.t, opt.v);
            const double cost = timingCost(data, opt.t, opt.v);
            if (check.ok && cost < std::min(result.searchCost, stretchCost))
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
        if (result.status != TimingStatus::Optimal && fromStretches)
        {
            result.status = TimingStatus::Optimal;
            result.timestamps = stretchT;
            result.speeds = stretchV;
            result.cost = stretchCost;
            result.maxViolation = verifyTiming(data, stretchT, stretchV).maxViolation;
            result.message = "optimised stretch by stretch (between cusps)";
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
                return withIntervals();
            }
            result.status = TimingStatus::FeasibleFallback;
            result.timestamps = found.t;
            result.speeds = found.v;
            result.cost = result.searchCost;
            result.maxViolation = searchCheck.maxViolation;
            result.message = fallbackReason;
        }
        result.departureTime = result.timestamps.front();
        // The default geometry is called directly (no copy of the path, no std::function per row); the rows
        // advance along the path, so the last row's segment is the hint for the next.
        if (geometry)
            result.trajectory =
                sampleTrajectory(path, geometry, result.timestamps, result.speeds, options_.sampleTimeStep,
                                 options_.sampleDistanceStep, start.time, options_.cuspDwell);
        else
        {
            std::size_t segment = 0;
            const auto linear = [&](double s)
            {
                while (segment + 2 < path.size() && path[segment + 1].s <= s)
                    ++segment;
                return detail::linearPathNode(path, s, segment);
            };
            result.trajectory = sampleWith(path, linear, result.timestamps, result.speeds, options_.sampleTimeStep,
                                           options_.sampleDistanceStep, start.time, options_.cuspDwell);
        }
        for (const lastmile::TrajectorySample &row : result.trajectory)
            if (!std::isfinite(row.x) || !std::isfinite(row.y) || !std::isfinite(row.theta) ||
                !std::isfinite(row.kappa))
            {
                // Only a caller geometry can produce this (the linear one is finite for a finite path).
                TimingResult bad;
                bad.status = TimingStatus::InvalidInput;
                bad.message =
                    "the path geometry returned a non-finite pose or curvature at s = " + std::to_string(row.s) + " m";
                return bad;
            }
        return withIntervals();
    }

    bool TimingPlanner::timeStretchwise(const TimingProblemData &data, std::vector<double> &t,
                                        std::vector<double> &v) const
    {
        const std::size_t n = data.nodeCount();
        t.assign(n, 0.0);
        v.assign(n, 0.0);
        const LayeredIntervalSearch search(options_.search);
        const TimingOptimizer optimizer(options_.optimizer);
        std::size_t a = 0;
        double departure = data.startTime;
        for (std::size_t b = 1; b < n; ++b)
        {
            if (!data.atRest(b))
                continue;
            const TimingProblemData stretch = stretchProblem(data, a, b, t[a], departure);
            if (!std::isfinite(stretch.minimumTime))
                return false;
            const IntervalSearchResult found = search.search(stretch);
            if (!found.found)
                return false;
            std::vector<double> ts = found.t, vs = found.v;
            const OptimizationOutcome opt =
                optimizer.optimize(stretch, boundsForSequence(stretch, found.sequence), found.t, found.v);
            if (verifyTiming(stretch, opt.t, opt.v).ok &&
                timingCost(stretch, opt.t, opt.v) < timingCost(stretch, found.t, found.v))
            {
                ts = opt.t;
                vs = opt.v;
            }
            // Node a keeps the previous stretch's arrival (the stretch's own t[0] is the departure after the dwell).
            for (std::size_t k = a == 0 ? 0 : 1; k < ts.size(); ++k)
            {
                t[a + k] = ts[k];
                v[a + k] = vs[k];
            }
            departure = t[b] + data.dwell(b);
            a = b;
        }
        return true;
    }

    IntervalList TimingPlanner::startPoseSafeIntervals(const GeometricPath &path, const StartMotion &start,
                                                       const ObstacleList &obstacles) const
    {
        const std::vector<IntervalList> node =
            safeIntervalCalculator(start.time).nodeSafeIntervals(GeometricPath{path.front()}, obstacles);
        return node.empty() ? IntervalList{} : node.front();
    }

    std::string TimingPlanner::startBlockedMessage(const GeometricPath &path, const StartMotion &start,
                                                   const ObstacleList &obstacles, const TimingProblemData &data) const
    {
        const IntervalList pose =
            data.startPoseSafe.empty() ? startPoseSafeIntervals(path, start, obstacles) : data.startPoseSafe;
        const int k = findInterval(pose, start.time);
        if (k < 0)
            return "the start pose is in collision at the start time";
        if (start.speed > 0.0)
            return "the start pose is free at the start time, but the first segment (nodes 0-1) is not: the car cannot "
                   "leave the start then, and a moving car cannot wait there: plan again later";
        if (!options_.search.waitAtStart)
            return "the start pose is free at the start time, but the first segment (nodes 0-1) is not, and waiting at "
                   "the start is switched off (IntervalSearchOptions::waitAtStart): plan again later";
        return "the start pose is free at the start time, but the first segment (nodes 0-1) is not, and it does not "
               "open again before the start pose's safe interval ends at t = " +
               std::to_string(pose[static_cast<std::size_t>(k)].end) +
               " s (within the horizon): waiting at the start does not help; plan again later";
    }

    lastmile::Trajectory sampleTrajectory(const GeometricPath &path, const PathGeometry &geometry,
                                          const std::vector<double> &t, const std::vector<double> &v, double timeStep,
                                          double distanceStep, double startTime, double cuspDwell)
    {
        return sampleWith(path, geometry, t, v, timeStep, distanceStep, startTime, cuspDwell);
    }
} // namespace lastmile::timing
