// `lastmile plan`: plan a scenario's static path with CurveBiRRT and write it as a timed trajectory.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>

#include <boost/program_options.hpp>

#include "CommandLine.h"
#include "Commands.h"
#include "OutputFormat.h"
#include "PlanSvg.h"
#include "TimingSvg.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"
#include "lastmile/replanning/MotionCorridor.h"
#include "lastmile/timing/MinimumTraversalTime.h"
#include "lastmile/timing/ScriptedObstaclePrediction.h"
#include "lastmile/timing/TimingPlanner.h"
#include "sim/RunFolder.h"

namespace po = boost::program_options;

namespace lastmile::cli
{
    namespace
    {
        /** Row spacing of the trajectory file (the format allows 0.1 m and 0.1 s; stay below both). */
        constexpr double ROW_SPACING_M = 0.05;
        constexpr double ROW_SPACING_S = 0.05;

        /**
         * The fastest profile along the path's arc length [s0, L] from v0 to rest with v <= vmax, |a| <= amax:
         * the forward/backward pass, v(s) = min(vmax, sqrt(v0^2 + 2 amax (s - s0)), sqrt(2 amax (L - s))). (The
         * timing library has only the total time, so the profile lives here.) Time at each node from
         * the exact travel time of the piecewise-constant-acceleration motion between them.
         */
        Trajectory timeFastest(const GeometricPath &path, double v0, double vmax, double amax)
        {
            const double s0 = path.front().s, L = path.back().s;
            const auto speedAt = [&](double s)
            {
                return std::min(
                    {vmax, std::sqrt(v0 * v0 + 2.0 * amax * (s - s0)), std::sqrt(std::max(0.0, 2.0 * amax * (L - s)))});
            };
            Trajectory out;
            double t = 0.0;
            for (std::size_t i = 0; i < path.size(); ++i)
            {
                const PathNode &n = path[i];
                const double v = i + 1 == path.size() ? 0.0 : speedAt(n.s);
                if (i > 0)
                {
                    const double ds = n.s - path[i - 1].s;
                    const double vPrev = out.back().v;
                    t += ds > 0.0 ? 2.0 * ds / std::max(vPrev + v, 1e-9) : 0.0;
                }
                TrajectorySample row;
                row.t = t;
                row.x = n.pose.x;
                row.y = n.pose.y;
                row.theta = n.pose.theta;
                row.kappa = n.kappa;
                row.s = n.s;
                row.v = v;
                out.push_back(row);
            }
            for (std::size_t i = 0; i + 1 < out.size(); ++i)
            {
                const double dt = out[i + 1].t - out[i].t;
                out[i].a = dt > 0.0 ? (out[i + 1].v - out[i].v) / dt : 0.0;
            }
            return out;
        }

        /**
         * Insert rows so that consecutive rows are at most \e maxDt apart (constant acceleration in
         * between), their poses and curvatures from the path \e segments at their arc length, not interpolated.
         */
        Trajectory refineInTime(const Trajectory &in, double maxDt, const std::vector<CurveSegment> &segments)
        {
            Trajectory out;
            for (std::size_t i = 0; i < in.size(); ++i)
            {
                if (i > 0)
                {
                    const TrajectorySample &p = in[i - 1], &q = in[i];
                    const double dt = q.t - p.t;
                    const int n = static_cast<int>(std::ceil(dt / maxDt));
                    for (int k = 1; k < n; ++k)
                    {
                        const double tau = dt * k / n;
                        TrajectorySample r = p;
                        r.t = p.t + tau;
                        r.v = p.v + p.a * tau;
                        r.s = std::min(q.s, p.s + p.v * tau + 0.5 * p.a * tau * tau);
                        const PathNode at = pathStateAt(segments, r.s);
                        r.x = at.pose.x;
                        r.y = at.pose.y;
                        r.theta = normalizeAngle(at.pose.theta);
                        r.kappa = at.kappa;
                        out.push_back(r);
                    }
                }
                out.push_back(in[i]);
            }
            return out;
        }

        /** "plan.svg" -> "plan.timing.svg": the Fig. 7 picture beside the plan picture. */
        std::string timingSvgPath(const std::string &svgPath)
        {
            const std::string ext = ".svg";
            const bool hasExt =
                svgPath.size() > ext.size() && svgPath.compare(svgPath.size() - ext.size(), ext.size(), ext) == 0;
            return (hasExt ? svgPath.substr(0, svgPath.size() - ext.size()) : svgPath) + ".timing.svg";
        }

        /** The path timed against the scenario's scripted moving obstacles (timing library). */
        /** The scenario's moving obstacles as the timing sees them: their scripts, known in advance. */
        timing::ObstacleList scriptedPredictions(const Scenario &scenario)
        {
            timing::ObstacleList obstacles;
            for (const MovingObstacle &o : scenario.movingObstacles)
                obstacles.push_back(std::make_shared<timing::ScriptedObstaclePrediction>(o));
            return obstacles;
        }

        /** Longest --time-limit, s (a day). */
        constexpr double MAX_TIME_LIMIT_S = 86400.0;

        /** The obstacle-free minimum time to drive \e segments from start.v to rest; infinite when the car
         * cannot stop within them. */
        double minimumPathTime(const Scenario &scenario, const std::vector<CurveSegment> &segments)
        {
            return timing::minimumTraversalTime(totalLength(segments), std::max(0.0, scenario.start.v),
                                                {scenario.vehicle.maxSpeed, scenario.vehicle.maxAccel});
        }

        /**
         * The timing horizon for \e segments: TimingOptions' default (60 s), or three times the path's minimum
         * traversal time when that is longer, so that a slow car can still wait for the obstacles. Not the
         * scenario's time_limit, which only the simulator reads (docs/formats.md 1.5).
         */
        double timingHorizon(const Scenario &scenario, const std::vector<CurveSegment> &segments)
        {
            const double fallback = timing::TimingOptions().horizon;
            const double tmin = minimumPathTime(scenario, segments);
            return std::isfinite(tmin) ? std::max(fallback, 3.0 * tmin) : fallback;
        }

        timing::TimingResult timePath(const Scenario &scenario, const std::vector<CurveSegment> &segments)
        {
            const timing::ObstacleList obstacles = scriptedPredictions(scenario);
            timing::TimingOptions options;
            options.horizon = timingHorizon(scenario, segments);
            options.nodeIntervals = true; // the Fig. 7 picture (--svg) shows them
            const timing::TimingPlanner planner(scenario.vehicle, options);
            timing::StartMotion start;
            start.speed = std::max(0.0, scenario.start.v);
            return planner.plan(segmentNodes(segments), start, obstacles,
                                [&segments](double s) { return pathStateAt(segments, s); });
        }

        /** The one human line on stderr for a search that found no path (the JSON on stdout says it too). */
        void reportSearchFailure(ScenarioPlanStatus status, double timeLimit)
        {
            switch (status)
            {
            case ScenarioPlanStatus::Solved:
                return;
            case ScenarioPlanStatus::Timeout:
                std::fprintf(stderr, "lastmile plan: no path found within the time limit of %g s\n", timeLimit);
                return;
            case ScenarioPlanStatus::InvalidStart:
                std::fprintf(stderr,
                             "lastmile plan: the start state is in collision, out of bounds or beyond max_curvature\n");
                return;
            case ScenarioPlanStatus::InvalidGoal:
                std::fprintf(stderr, "lastmile plan: the goal pose is in collision or out of bounds\n");
                return;
            case ScenarioPlanStatus::NoPath:
                std::fprintf(stderr, "lastmile plan: the planner ended without a path\n");
                return;
            }
        }

        /**
         * The scenario with the closed loop's replan corridor added as static obstacles: where the
         * scripted obstacles sweep within the horizon while the car, starting at rest or start.v, could
         * meet them, grown by the timing's covering-circle overhang, never over the start or the goal
         * (replanning::motionCorridor). A path planned in it keeps out of the obstacles' way where it can.
         */
        Scenario withMotionCorridor(const Scenario &scenario, double horizon)
        {
            replanning::CarState car;
            car.pose = scenario.start.pose;
            car.kappa = scenario.start.kappa;
            car.v = std::max(0.0, scenario.start.v);
            replanning::CorridorParams params;
            params.horizon = horizon;
            Scenario out = scenario;
            for (StaticObstacle &o : replanning::motionCorridor(scriptedPredictions(scenario), car, scenario, params))
                out.staticObstacles.push_back(std::move(o));
            return out;
        }

        double maxAbsCurvature(const std::vector<CurveSegment> &segments)
        {
            double k = 0.0;
            for (const CurveSegment &s : segments)
                k = std::max(k, s.curve.maxAbsCurvature());
            return k;
        }

        /** The options of one `lastmile plan` run. */
        struct PlanOptions
        {
            std::string scenarioPath, outPath, svgPath, sampling{"gmm"}, seedArg{"1"}, objective{"length"};
            unsigned int seed{1};
            bool firstSolution{false}, progress{false}, verbose{false};
            bool improveGiven{false}; ///< --improve was given (else DEFAULT_IMPROVEMENT_SHARE of the time limit)
            double timeLimit{2.0}, improve{0.0};

            /** The improvement time, s: --improve, else DEFAULT_IMPROVEMENT_SHARE of --time-limit. */
            double improvementTime() const { return improveGiven ? improve : DEFAULT_IMPROVEMENT_SHARE * timeLimit; }
        };

        /** What planning and timing gave. */
        struct PlanOutcome
        {
            ScenarioPlan search;               ///< the search whose path is used (the detour's, if adopted)
            std::string status;                ///< the summary's "status"
            double planMs{0.0};                ///< wall time of every search made
            Trajectory trajectory;             ///< empty when no trajectory is written
            bool timedAgainstObstacles{false}; ///< the path was timed against the scripted obstacles
            timing::TimingResult timed;        ///< that timing
            std::optional<Scenario> pictured;  ///< the corridor scenario, when the path was planned around it

            bool done() const { return !trajectory.empty(); }
        };

        po::options_description planOptionsDescription(PlanOptions &o)
        {
            po::options_description desc(
                "lastmile plan [SCENARIO.json] --out traj.csv [options]\n\n"
                "Plans a curvature-continuous path with CurveBiRRT (reversing with cusps when\n"
                "vehicle.max_reverse_speed > 0), improves it for 55 %\n"
                "of --time-limit (anytime, by --objective, restarting the search every quarter of\n"
                "that and keeping the best route), shortens and smooths it, and writes it\n"
                "timed with the fastest profile max_speed/max_accel allow (start.v to a stop),\n"
                "or, when the scenario has moving obstacles, with the safe-interval timing\n"
                "against their scripted trajectories (open loop). If that path cannot be timed\n"
                "safely, one more is planned around the regions the obstacles sweep (JSON\n"
                "\"path_replanned\": true); status \"no_safe_timing\" if neither can be timed.\n"
                "Without a scenario: the paper's random 15-disk world (seed --seed).\n"
                "Prints a one-line JSON summary. Exit 0 path written; 1 no path (status\n"
                "\"timeout\", \"invalid_start\", \"invalid_goal\", \"no_path\" or \"no_safe_timing\",\n"
                "and one line on standard error; no trajectory written, --svg still drawn); 2 bad\n"
                "input or an output that cannot be written (checked before planning; nothing written).\n"
                "All outputs replace the old files together (docs/cli.md).\n\n"
                "options");
            desc.add_options()("help,h", "this help")("scenario", po::value(&o.scenarioPath), "scenario file")(
                "out", po::value(&o.outPath), "trajectory CSV to write (required)")(
                "svg", po::value(&o.svgPath), "picture of trees, samples and path")(
                "seed", po::value(&o.seedArg)->default_value("1"), "planner seed (and disk world seed), 0..4294967295")(
                "time-limit", po::value(&o.timeLimit)->default_value(2.0),
                "planning time limit, s")("sampling", po::value(&o.sampling)->default_value("gmm"), "gmm | random")(
                "improve", po::value(&o.improve),
                "after the first path, keep planning this long (s) for better routes\n"
                "(CurveBiRRT's improvement_time; within --time-limit; default 55 % of it;\n"
                "0: no improvement, the path is still shortened)")(
                "objective", po::value(&o.objective)->default_value("length"),
                "what the improvement minimises: length | smooth (length, curvature rate, clearance)")(
                "first-solution", po::bool_switch(&o.firstSolution),
                "the paper's behaviour: the planner's first path as found (no improvement, no "
                "shortening)")("progress", po::bool_switch(&o.progress),
                               "print the best cost on standard error whenever a better route is found");
            addVerboseOption(desc, o.verbose);
            return desc;
        }

        /** Empty when the parsed options are usable, else the message (without the command's name). */
        std::string planOptionsProblem(PlanOptions &o)
        {
            if (o.outPath.empty())
                return "--out is required";
            // At most a day: OMPL's deadline (now + limit in nanoseconds) overflows above ~9.2e9 s, and such a
            // limit then timed out at once.
            char range[128];
            if (!(o.timeLimit > 0.0) || !(o.timeLimit <= MAX_TIME_LIMIT_S))
            {
                std::snprintf(range, sizeof range, "--time-limit must be a number of seconds in (0, %g]",
                              MAX_TIME_LIMIT_S);
                return range;
            }
            if (o.improveGiven && o.firstSolution)
                return "--improve and --first-solution exclude each other";
            if (!(o.improve >= 0.0) || !(o.improve <= MAX_TIME_LIMIT_S))
            {
                std::snprintf(range, sizeof range, "--improve must be a number of seconds in [0, %g]",
                              MAX_TIME_LIMIT_S);
                return range;
            }
            std::uint64_t seed = 0;
            if (std::string why = parseSeed(o.seedArg, std::numeric_limits<unsigned int>::max(), seed); !why.empty())
                return why;
            o.seed = static_cast<unsigned int>(seed);
            if (o.sampling != "gmm" && o.sampling != "random")
                return "--sampling must be gmm or random, got '" + o.sampling + "'";
            if (!isObjectiveName(o.objective))
                return "--objective must be one of " + objectiveNameList() + ", got '" + o.objective + "'";
            return "";
        }

        /** Parses and checks \e args into \e o; an exit status when the command ends here (help, bad input). */
        std::optional<int> parsePlanOptions(const std::vector<std::string> &args, PlanOptions &o)
        {
            const po::options_description desc = planOptionsDescription(o);
            po::positional_options_description pos;
            pos.add("scenario", 1);
            po::variables_map vm;
            if (const auto stop = parseCommandLine("plan", args, desc, pos, vm, [&desc] { std::cout << desc << "\n"; }))
                return stop;
            o.improveGiven = vm.count("improve") > 0;
            if (const std::string why = planOptionsProblem(o); !why.empty())
            {
                std::fprintf(stderr, "lastmile plan: %s\n", why.c_str());
                return EXIT_BAD_INPUT;
            }
            return std::nullopt;
        }

        /** --progress: one line per better route, seconds since the search began and the cost. */
        std::function<void(double)> progressPrinter()
        {
            const auto start = std::chrono::steady_clock::now();
            return [start](double cost)
            {
                const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                std::fprintf(stderr, "lastmile plan: %.3f s: best cost %.6g\n", t, cost);
            };
        }

        ScenarioPlanningOptions planningOptions(const PlanOptions &o)
        {
            ScenarioPlanningOptions planning =
                o.firstSolution ? ScenarioPlanningOptions::firstSolution() : defaultQualityOptions(o.improvementTime());
            planning.seed = o.seed;
            planning.sampling = o.sampling;
            planning.objective = o.objective;
            planning.shortcutTimeLimit = o.timeLimit;
            planning.optimizeTimeLimit = o.timeLimit;
            if (o.progress)
                planning.onSolution = progressPrinter();
            return planning;
        }

        /** The safe-interval timing against the scripted obstacles; if it fails, one more path, planned
            around the regions they sweep (the open-loop stand-in for the closed loop's replanning), is
            kept when it can be timed safely. */
        void timeAgainstObstacles(const Scenario &scenario, const PlanOptions &o, PlanOutcome &r)
        {
            r.timedAgainstObstacles = true;
            r.timed = timePath(scenario, r.search.segments);
            if (!r.timed.ok())
            {
                Scenario around = withMotionCorridor(scenario, timingHorizon(scenario, r.search.segments));
                ScenarioPlan detour = planScenario(around, o.timeLimit, planningOptions(o));
                r.planMs += detour.solveMs;
                if (detour.solved())
                {
                    timing::TimingResult retimed = timePath(scenario, detour.segments);
                    if (retimed.ok())
                    {
                        r.search = std::move(detour);
                        r.timed = std::move(retimed);
                        r.pictured = std::move(around);
                    }
                }
            }
            if (!r.timed.ok())
            {
                r.status = "no_safe_timing";
                std::fprintf(stderr, "lastmile plan: no safe timing: %s\n", r.timed.message.c_str());
            }
            else
                r.trajectory = r.timed.trajectory;
        }

        /**
         * The fastest profile of a path cut at its cusps (splitAtCusps()): every stretch of one direction from rest
         * (the first from \e v0) to rest at its direction's speed limit, the car standing timing::DEFAULT_CUSP_DWELL at
         * each cusp (rows ROW_SPACING_S apart); v and a negative while reversing.
         */
        Trajectory timeFastestByStretch(const VehicleParams &vehicle,
                                        const std::vector<std::vector<CurveSegment>> &stretches, double v0)
        {
            Trajectory out;
            for (const std::vector<CurveSegment> &stretch : stretches)
            {
                const bool reverse = stretch.front().start.reverse;
                const double vmax = reverse ? vehicle.maxReverseSpeed : vehicle.maxSpeed;
                const Trajectory rows = refineInTime(
                    timeFastest(sampleSegments(stretch, ROW_SPACING_M), out.empty() ? v0 : 0.0, vmax, vehicle.maxAccel),
                    ROW_SPACING_S, stretch);
                double shift = 0.0;
                if (!out.empty()) // standing at the cusp; the stretch's first row ends the dwell
                {
                    const TrajectorySample stop = out.back();
                    for (double wait = ROW_SPACING_S; wait < timing::DEFAULT_CUSP_DWELL - 1e-9; wait += ROW_SPACING_S)
                    {
                        out.push_back(stop);
                        out.back().t = stop.t + wait;
                    }
                    shift = stop.t + timing::DEFAULT_CUSP_DWELL;
                }
                for (TrajectorySample row : rows)
                {
                    row.t += shift;
                    if (reverse)
                    {
                        row.v = -row.v;
                        row.a = -row.a;
                    }
                    out.push_back(row);
                }
            }
            return out;
        }

        /** The fastest profile along the path from start.v to a stop (timeFastestByStretch()), if the car can
            stop within its first stretch. */
        void timeFastestProfile(const Scenario &scenario, PlanOutcome &r)
        {
            const std::vector<CurveSegment> &segments = r.search.segments;
            const double v0 = std::max(0.0, scenario.start.v);
            const std::vector<std::vector<CurveSegment>> stretches = splitAtCusps(segments);
            const std::vector<CurveSegment> &firstStretch = stretches.front();
            if (!std::isfinite(minimumPathTime(scenario, firstStretch)))
            {
                r.status = "no_safe_timing";
                std::fprintf(stderr,
                             "lastmile plan: no safe timing: the car cannot stop at the goal or first cusp from its "
                             "start speed %g m/s within the path's %g m (braking at max_accel takes %g m)\n",
                             v0, totalLength(firstStretch), v0 * v0 / (2.0 * scenario.vehicle.maxAccel));
                return;
            }
            r.trajectory = timeFastestByStretch(scenario.vehicle, stretches, v0);
        }

        /** The path search, then its timing: against the scripted obstacles if there are any. */
        PlanOutcome planAndTime(const Scenario &scenario, const PlanOptions &o)
        {
            PlanOutcome r;
            r.search = planScenario(scenario, o.timeLimit, planningOptions(o));
            r.planMs = r.search.solveMs;
            r.status = r.search.statusName();
            reportSearchFailure(r.search.status, o.timeLimit);
            if (!r.search.solved())
                return r;
            if (!scenario.movingObstacles.empty())
                timeAgainstObstacles(scenario, o, r);
            else
                timeFastestProfile(scenario, r);
            return r;
        }

        void writePlanOutputs(OutputSet &outputs, const PlanOptions &o, const Scenario &scenario, PlanOutcome &r)
        {
            const std::vector<CurveSegment> &segments = r.search.segments;
            if (!o.svgPath.empty())
            {
                outputs.write(o.svgPath,
                              viz::renderPlanSvg(r.pictured ? *r.pictured : scenario, *r.search.planner, segments));
                if (r.timedAgainstObstacles)
                    outputs.write(timingSvgPath(o.svgPath), viz::drawTimingSvg(r.timed, segmentNodes(segments),
                                                                               viz::profileLimits(scenario.vehicle)));
            }
            if (r.done())
            {
                // Table curves end exactly on +-kmax and the fastest profile runs at +-amax; their evaluation
                // can overshoot by rounding (1e-16..1e-11), which a strict checker of the file would report.
                snapRoundingToLimits(r.trajectory, scenario.vehicle);
                outputs.write(o.outPath, sim::trajectoryFileContent(o.outPath, r.trajectory));
            }
        }

        /** The one-line JSON summary on standard output. */
        nlohmann::ordered_json planSummary(const PlanOutcome &r, const PlanOptions &o, const Scenario &scenario)
        {
            const std::vector<CurveSegment> &segments = r.search.segments;
            nlohmann::ordered_json json;
            json["status"] = r.status;
            json["planning_ms"] = r.planMs;
            json["nodes"] = r.search.planner->nodeCount();
            json["iterations"] = r.search.planner->iterationCount();
            if (r.timedAgainstObstacles)
                json["timing"] = timing::toString(r.timed.status);
            if (r.pictured)
                json["path_replanned"] = true;
            if (r.timedAgainstObstacles && !r.done())
                json["blocking_node"] = r.timed.blockingNode;
            if (r.search.solved())
            {
                json["path_length"] = totalLength(segments);
                json["max_curvature"] = snapToLimit(maxAbsCurvature(segments), scenario.vehicle.maxCurvature);
            }
            if (r.search.solved() && !o.firstSolution)
            {
                json["objective"] = o.objective;
                json["first_path_length"] = totalLength(r.search.planner->firstSolutionSegments());
                json["raw_path_length"] = r.search.rawLength;
                json["shortcut_ms"] = r.search.shortcutMs;
                json["optimize_ms"] = r.search.optimizeMs;
            }
            if (r.done())
                json["duration"] = r.trajectory.back().t;
            return json;
        }
    } // namespace

    /** The command itself; runWritingOutputs() turns its OutputErrors into exit status 2. */
    static int planCommand(const std::vector<std::string> &args)
    {
        PlanOptions o;
        if (const auto stop = parsePlanOptions(args, o))
            return *stop;
        Scenario scenario;
        try
        {
            scenario = o.scenarioPath.empty() ? makeDiskWorld(o.seed) : loadScenario(o.scenarioPath);
        }
        catch (const ScenarioError &e)
        {
            std::fprintf(stderr, "lastmile plan: %s\n", e.what());
            return EXIT_BAD_INPUT;
        }

        // Every output is checked (and its temporary file made) before the search: a run that cannot
        // write them fails at once. They replace existing files together at the end.
        OutputSet outputs;
        outputs.add(o.outPath, "--out");
        if (!o.svgPath.empty())
        {
            outputs.add(o.svgPath, "--svg");
            if (!scenario.movingObstacles.empty())
                outputs.add(timingSvgPath(o.svgPath), "--svg");
        }

        const OmplMessages messages(o.verbose);
        PlanOutcome r = planAndTime(scenario, o);
        writePlanOutputs(outputs, o, scenario, r);
        outputs.commit();
        std::printf("%s\n", dumpJson(planSummary(r, o, scenario)).c_str());
        return r.done() ? EXIT_DONE : EXIT_NOT_DONE;
    }

    int runPlan(const std::vector<std::string> &args)
    {
        return runWritingOutputs("plan", [&args] { return planCommand(args); });
    }
} // namespace lastmile::cli
