#include "sim/ClosedLoopDriver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <variant>

#include <ompl/base/PlannerStatus.h>
#include <ompl/util/Console.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "sim/CappedPrediction.h"

namespace lastmile::sim
{
    namespace
    {
        /** Junctions closer than this ahead of the car are dropped: the timing needs no tiny segment. */
        constexpr double MIN_SEGMENT = 0.05;

        timing::TimingOptions timingOptions(const ClosedLoopConfig &config)
        {
            timing::TimingOptions o;
            o.horizon = config.timingHorizon;
            return o;
        }

        timing::TrackerConfig trackerConfig(const Scenario &scenario, const ClosedLoopConfig &config)
        {
            SensingConfig sensing = scenario.sensing;
            sensing.positionNoiseStd *= config.noiseScale;
            return timing::TrackerConfig::fromSensing(sensing);
        }
    } // namespace

    const char *toString(CycleOutcome outcome)
    {
        switch (outcome)
        {
        case CycleOutcome::Timed:
            return "timed";
        case CycleOutcome::Kept:
            return "kept";
        case CycleOutcome::Braking:
            return "braking";
        case CycleOutcome::Replanned:
            return "replanned";
        case CycleOutcome::Warmup:
            return "warmup";
        }
        return "?";
    }

    ClosedLoopDriver::ClosedLoopDriver(Scenario scenario, const ClosedLoopConfig &config, std::uint64_t seed)
        : scenario_(std::move(scenario)), config_(config), seed_(seed),
          timer_(scenario_.vehicle, timingOptions(config)), tracker_(trackerConfig(scenario_, config))
    {
        const std::string why = config_.validate();
        if (!why.empty())
            throw std::invalid_argument("closed-loop config: " + why);
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    }

    bool ClosedLoopDriver::planPath(const Scenario &problem, double timeLimit,
                                    std::vector<CurveSegment> &segments) const
    {
        try
        {
            const auto ss = makeScenarioSetup(problem);
            auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
            // A fresh, reproducible, non-zero seed per attempt (0 would mean OMPL's global seeding).
            const auto mixed =
                static_cast<unsigned int>((seed_ * 2654435761ULL + 97ULL * planAttempts_) % 4000000000ULL);
            planner->setSeed(mixed + 1u);
            ss->setup();
            if (ss->solve(timeLimit) != ompl::base::PlannerStatus::EXACT_SOLUTION)
                return false;
            segments = planner->solutionSegments();
            return !segments.empty();
        }
        catch (const std::exception &)
        {
            return false; // e.g. a start pose the replan problem cannot use: keep driving the old path
        }
    }

    bool ClosedLoopDriver::initialize()
    {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<CurveSegment> segments;
        ++planAttempts_;
        const bool found = planPath(scenario_, config_.initialPlanTime, segments);
        bool ok = false;
        if (found)
        {
            CarState car;
            const PathNode first = segments.front().start;
            car.pose = first.pose;
            car.kappa = first.kappa;
            car.pathS = first.s;
            car.v = std::clamp(scenario_.start.v, 0.0, scenario_.vehicle.maxSpeed);
            motion_ = PlannedMotion(segments, {{0.0, car.pathS, 0.0}});
            // At rest the car stands until the warm-up is over; moving, it cannot wait.
            ok = car.v <= 0.0 ? true : timeRemaining(segments, car, motion_);
            if (ok)
                paths_.push_back(segments);
        }
        initialPlanningMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return ok;
    }

    timing::ObstacleList ClosedLoopDriver::cappedPredictions() const
    {
        timing::ObstacleList out;
        const double capAt = tracker_.lastScanTime() + config_.uncertaintyCapTime;
        for (const auto &p : tracker_.predictions())
            out.push_back(std::make_shared<CappedPrediction>(p, capAt, config_.uncertaintyInflation));
        return out;
    }

    bool ClosedLoopDriver::timeRemaining(const std::vector<CurveSegment> &segments, const CarState &car,
                                         PlannedMotion &out) const
    {
        const GeometricPath junctions = segmentNodes(segments);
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
        start.speed = std::clamp(car.v, 0.0, scenario_.vehicle.maxSpeed);
        start.acceleration = std::clamp(car.a, -scenario_.vehicle.maxAccel, scenario_.vehicle.maxAccel);
        const timing::TimingResult r =
            timer_.plan(path, start, predictions_, [&segments](double s) { return pathStateAt(segments, s); });
        if (!r.ok())
            return false;
        out = PlannedMotion::fromTrajectory(segments, r.trajectory, path.front().s);
        return !out.empty();
    }

    bool ClosedLoopDriver::motionClear(const PlannedMotion &motion, double t) const
    {
        if (motion.empty())
            return true;
        const CircleFootprint car(scenario_.vehicle.length, scenario_.vehicle.width);
        // Samples every 0.1 s: between them a car circle moves at most vmax * 0.05 s from the nearer sample.
        constexpr double STEP = 0.1;
        const double margin = scenario_.vehicle.maxSpeed * STEP / 2.0;
        // Standing after its end counts too: an obstacle may drive into the waiting car.
        const double end = t + config_.timingHorizon;
        std::vector<double> offsets;
        double r = 0.0;
        for (double tau = t; tau <= end + 1e-9; tau += STEP)
        {
            const CarState s = motion.stateAt(tau);
            const std::vector<Circle> circles = car.circlesAt(s.pose);
            for (const auto &p : predictions_)
            {
                p->coveringCircles(offsets, r);
                const Pose2 o = p->poseAt(tau);
                const double reach = r + p->uncertaintyRadius(tau) + margin;
                for (double d : offsets)
                {
                    const Eigen::Vector2d c(o.x + d * std::cos(o.theta), o.y + d * std::sin(o.theta));
                    for (const Circle &k : circles)
                        if ((k.centre - c).norm() <= k.radius + reach)
                            return false;
                }
            }
        }
        return true;
    }

    bool ClosedLoopDriver::replanPath(const CarState &car, PlannedMotion &out)
    {
        Scenario problem = scenario_;
        problem.start.pose = car.pose;
        problem.start.kappa = std::clamp(car.kappa, -scenario_.vehicle.maxCurvature, scenario_.vehicle.maxCurvature);
        problem.start.v = std::clamp(car.v, 0.0, scenario_.vehicle.maxSpeed);
        // Tracked obstacles that have stopped become static: the new path goes round them.
        for (const timing::Track *track : tracker_.confirmedTracks())
        {
            if (track->filter.velocity().norm() >= config_.stoppedSpeed)
                continue;
            const Pose2 pose = tracker_.prediction(*track).poseAt(car.t);
            const double g = config_.stoppedInflation;
            // Built in place: GCC 12 reports a false "maybe-uninitialized" for a moved-in variant temporary.
            if (track->shape.type == ObstacleShape::Type::Disk)
            {
                auto &disk =
                    std::get<DiskObstacle>(problem.staticObstacles.emplace_back(std::in_place_type<DiskObstacle>));
                disk.centre = Eigen::Vector2d(pose.x, pose.y);
                disk.radius = track->shape.radius + g;
            }
            else
            {
                const RectangleCorners c =
                    orientedRectangle(pose, track->shape.length + 2 * g, track->shape.width + 2 * g);
                auto &poly = std::get<PolygonObstacle>(
                    problem.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>));
                poly.vertices.assign(c.begin(), c.end());
            }
        }
        ++planAttempts_;
        std::vector<CurveSegment> segments;
        if (!planPath(problem, config_.replanPlanTime, segments))
            return false;
        CarState start = car;
        start.pathS = segments.front().start.s;
        if (!timeRemaining(segments, start, out))
            return false;
        paths_.push_back(segments);
        return true;
    }

    CycleRecord ClosedLoopDriver::cycle(double t, const CarState &car, const std::vector<timing::DetectionScan> &scans)
    {
        const auto t0 = std::chrono::steady_clock::now();
        CycleRecord rec;
        rec.t = t;
        for (const timing::DetectionScan &scan : scans)
            tracker_.processScan(scan);
        predictions_ = cappedPredictions();
        rec.tracks = static_cast<int>(predictions_.size());

        PlannedMotion next;
        if (t + 1e-9 < config_.startupDelay && car.v <= 0.0 && replans() == 0)
            rec.outcome = CycleOutcome::Warmup;
        else if (timeRemaining(motion_.segments(), car, next))
        {
            motion_ = std::move(next);
            failingSince_ = -1.0;
            rec.outcome = CycleOutcome::Timed;
        }
        else
        {
            if (failingSince_ < 0.0)
                failingSince_ = t;
            bool replanned = false;
            if (t - failingSince_ >= config_.replanTimer - 1e-9)
            {
                rec.replanAttempted = true;
                replanned = replanPath(car, next);
                failingSince_ = replanned ? -1.0 : t; // a failed replan restarts the timer
            }
            if (replanned)
            {
                motion_ = std::move(next);
                rec.outcome = CycleOutcome::Replanned;
            }
            else if (motionClear(motion_, t))
                rec.outcome = CycleOutcome::Kept;
            else
            {
                motion_ = motion_.braking(car, scenario_.vehicle.maxAccel);
                rec.outcome = CycleOutcome::Braking;
            }
        }
        rec.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return rec;
    }
} // namespace lastmile::sim
