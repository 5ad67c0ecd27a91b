#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"
#include "lastmile/ompl_ext/planner/CurvePathOptimizer.h"
#include "lastmile/ompl_ext/planner/CurvePathShortcutter.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/planner/RouteGuideSampler.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

namespace lastmile
{
    namespace
    {
        double millisecondsSince(std::chrono::steady_clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }

        /**
         * \e step (the shortcut or the optimiser) run on the path under its own budget of \e timeLimit s from
         * now, or under the search's \e ptc when \e timeLimit is 0; its wall time in \e ms.
         */
        template <class Step>
        std::vector<CurveSegment> postProcessed(const Step &step, double timeLimit,
                                                const ompl::base::PlannerTerminationCondition &ptc, double &ms)
        {
            const auto start = std::chrono::steady_clock::now();
            std::vector<CurveSegment> out =
                timeLimit > 0.0 ? step(ompl::base::timedPlannerTerminationCondition(timeLimit)) : step(ptc);
            ms = millisecondsSince(start);
            return out;
        }

        ompl::base::OptimizationObjectivePtr objectiveFor(const ompl::base::SpaceInformationPtr &si,
                                                          const ScenarioPlanningOptions &options)
        {
            return options.objectiveFactory ? options.objectiveFactory(si) : makeObjective(options.objective, si);
        }

        /** \e search, or also the improvement's own condition, made when the planner has its first path. */
        ompl::base::PlannerTerminationCondition searchCondition(const ompl::base::PlannerTerminationCondition &search,
                                                                const CurveBiRRT &planner,
                                                                const ScenarioPlanningOptions &options)
        {
            if (!options.improvementStop || !(options.improvementTime > 0.0))
                return search;
            auto improvement = std::make_shared<std::optional<ompl::base::PlannerTerminationCondition>>();
            return ompl::base::PlannerTerminationCondition(
                [search, &planner, factory = options.improvementStop, improvement]
                {
                    if (search())
                        return true;
                    if (planner.solutionSegments().empty())
                        return false;
                    if (!*improvement)
                        *improvement = factory();
                    return (**improvement)();
                });
        }

        /** Reports to \e onSolution the costs below every one reported before (a restarted search's first
            paths may be worse than the route kept). */
        void reportSolutions(ompl::base::ProblemDefinition &pdef, const std::function<void(double)> &onSolution)
        {
            if (!onSolution)
                return;
            auto best = std::make_shared<double>(std::numeric_limits<double>::infinity());
            pdef.setIntermediateSolutionCallback(
                [onSolution, best](const ompl::base::Planner *, const std::vector<const ompl::base::State *> &,
                                   const ompl::base::Cost cost)
                {
                    if (!(cost.value() < *best))
                        return;
                    *best = cost.value();
                    onSolution(cost.value());
                });
        }

        /** True when the problem's goal is a PoseGoalRegion, which admits any curvature within the limit. */
        bool goalAdmitsAnyCurvature(const ompl::geometric::SimpleSetup &setup)
        {
            return dynamic_cast<const PoseGoalRegion *>(setup.getProblemDefinition()->getGoal().get()) != nullptr;
        }

        /** Restarts apply: a finite improvement time of the caller's clock shared between searches. */
        bool restarting(const ScenarioPlanningOptions &options)
        {
            return options.restartShare > 0.0 && options.improvementTime > 0.0 &&
                   std::isfinite(options.improvementTime) && !options.improvementStop;
        }

        /** Some search is guided by the free-space route (see ScenarioPlanningOptions::routeBias). */
        bool guiding(const ScenarioPlanningOptions &options)
        {
            return options.routeBias > 0.0 && options.guidedSearches > 0;
        }

        /**
         * The guide of \e scenario's searches: points around the free-space route of the footprint centre from
         * the start to the goal pose, led out of the start and into the goal along their headings for a turning
         * radius (none when there is no route, no FootprintValidityChecker to find it with, or the car may
         * reverse: the route is a forward car's); its length and wall time go to \e plan.
         */
        CurveBiRRT::GuideSampler routeGuide(const Scenario &scenario, const ScenarioPlanningOptions &options,
                                            ScenarioPlan &plan)
        {
            const auto start = std::chrono::steady_clock::now();
            const auto *checker = dynamic_cast<const FootprintValidityChecker *>(
                plan.setup->getSpaceInformation()->getStateValidityChecker().get());
            if (!checker || scenario.vehicle.maxReverseSpeed > 0.0) // the route is a forward car's
                return {};
            const FreeSpaceRoute route(checker->world(), scenario.start.pose, scenario.goal.pose,
                                       1.0 / scenario.vehicle.maxCurvature, options.routeResolution);
            plan.routeMs = millisecondsSince(start);
            if (!route.found() || !(route.length() > 0.0))
                return {};
            plan.routeLength = route.length();
            const auto sampler = std::make_shared<const RouteGuideSampler>(route.points());
            return [sampler](ompl::RNG &rng) { return sampler->sample(rng); };
        }

        /**
         * New searches of a second CurveBiRRT on \e plan's problem (cleared trees, seeds options.seed + 1,
         * + 2, ..., each improved for \e searchImprovement s) while \e ptc and a window of \e window s from now
         * last; \e plan.segments becomes the route of the lowest cost found. plan.planner stays the first
         * search's (its first path, trees and counts).
         */
        void restartSearches(ScenarioPlan &plan, const ompl::base::PlannerTerminationCondition &ptc, double window,
                             double searchImprovement, const ScenarioPlanningOptions &options,
                             const CurveBiRRT::GuideSampler &guide)
        {
            const ompl::base::PlannerTerminationCondition restarts =
                ompl::base::plannerOrTerminationCondition(ptc, ompl::base::timedPlannerTerminationCondition(window));
            const auto planner = std::make_shared<CurveBiRRT>(plan.setup->getSpaceInformation());
            planner->setSampling(options.sampling);
            planner->setImprovementTime(searchImprovement);
            planner->setProblemDefinition(plan.setup->getProblemDefinition());
            planner->setup();
            const auto score = [&options](double cost, const std::vector<CurveSegment> &segments)
            { return cost * (1.0 + options.restartWiggleCost * curvatureSignChanges(segments)); };
            double best = score(plan.planner->bestCost(), plan.segments);
            for (unsigned int k = 1; !restarts(); ++k)
            {
                planner->clear();
                planner->setSeed(options.seed == 0 ? 0 : options.seed + k);
                planner->setGuideSampler(k < options.guidedSearches ? guide : CurveBiRRT::GuideSampler(),
                                         options.routeBias);
                const ScenarioPlanStatus status = scenarioPlanStatus(planner->solve(restarts));
                if (status != ScenarioPlanStatus::Solved)
                    continue;
                std::vector<CurveSegment> segments = planner->solutionSegments();
                const double candidate = score(planner->bestCost(), segments);
                if (candidate < best)
                {
                    best = candidate;
                    plan.segments = std::move(segments);
                }
            }
        }
    } // namespace

    int curvatureSignChanges(const std::vector<CurveSegment> &segments)
    {
        if (segments.empty())
            return 0;
        int changes = 0, lastSign = 0;
        for (const PathNode &node : sampleSegments(segments, WIGGLE_SPACING))
        {
            if (std::abs(node.kappa) <= WIGGLE_CURVATURE)
                continue;
            const int sign = node.kappa > 0.0 ? 1 : -1;
            changes += lastSign != 0 && sign != lastSign ? 1 : 0;
            lastSign = sign;
        }
        return changes;
    }

    ScenarioPlanningOptions defaultQualityOptions(double improvementTime)
    {
        ScenarioPlanningOptions options;
        options.improvementTime = improvementTime;
        options.restartShare = DEFAULT_RESTART_SHARE;
        options.restartWiggleCost = DEFAULT_RESTART_WIGGLE_COST;
        // The loop's open-ended improvement (infinite, ended by improvementStop) and a plan without improvement
        // keep the paper's sampling.
        if (std::isfinite(improvementTime) && improvementTime > 0.0)
        {
            options.routeBias = DEFAULT_ROUTE_BIAS;
            options.guidedSearches = EVERY_SEARCH;
        }
        options.shortcut = true;
        options.optimize = true;
        return options;
    }

    const char *toString(ScenarioPlanStatus status)
    {
        switch (status)
        {
        case ScenarioPlanStatus::Solved:
            return "solved";
        case ScenarioPlanStatus::Timeout:
            return "timeout";
        case ScenarioPlanStatus::InvalidStart:
            return "invalid_start";
        case ScenarioPlanStatus::InvalidGoal:
            return "invalid_goal";
        case ScenarioPlanStatus::NoPath:
            return "no_path";
        }
        return "no_path";
    }

    ScenarioPlanStatus scenarioPlanStatus(const ompl::base::PlannerStatus &status)
    {
        switch (static_cast<ompl::base::PlannerStatus::StatusType>(status))
        {
        case ompl::base::PlannerStatus::EXACT_SOLUTION:
            return ScenarioPlanStatus::Solved;
        case ompl::base::PlannerStatus::TIMEOUT:
            return ScenarioPlanStatus::Timeout;
        case ompl::base::PlannerStatus::INVALID_START:
            return ScenarioPlanStatus::InvalidStart;
        case ompl::base::PlannerStatus::INVALID_GOAL:
            return ScenarioPlanStatus::InvalidGoal;
        default:
            return ScenarioPlanStatus::NoPath;
        }
    }

    ScenarioPlan planScenario(const Scenario &scenario, const TerminationConditionFactory &stop,
                              const ScenarioPlanningOptions &options)
    {
        ScenarioPlan plan;
        plan.setup = makeScenarioSetup(scenario);
        plan.planner = std::dynamic_pointer_cast<CurveBiRRT>(plan.setup->getPlanner());
        plan.planner->setSeed(options.seed);
        plan.planner->setSampling(options.sampling);
        const double searchImprovement = restarting(options)
                                             ? std::min(1.0, options.restartShare) * options.improvementTime
                                             : options.improvementTime;
        plan.planner->setImprovementTime(searchImprovement);
        plan.setup->setOptimizationObjective(objectiveFor(plan.setup->getSpaceInformation(), options));
        plan.setup->setup();
        reportSolutions(*plan.setup->getProblemDefinition(), options.onSolution);

        const ompl::base::PlannerTerminationCondition ptc = stop();
        const auto solveStart = std::chrono::steady_clock::now();
        const CurveBiRRT::GuideSampler guide = guiding(options) ? routeGuide(scenario, options, plan) : nullptr;
        if (options.guidedSearches > 0)
            plan.planner->setGuideSampler(guide, options.routeBias);
        plan.status = scenarioPlanStatus(plan.setup->solve(searchCondition(ptc, *plan.planner, options)));
        if (!plan.solved())
        {
            plan.solveMs = millisecondsSince(solveStart);
            return plan;
        }
        plan.segments = plan.planner->solutionSegments();
        plan.firstPathLength = totalLength(plan.planner->firstSolutionSegments());
        if (restarting(options))
            restartSearches(plan, ptc, options.improvementTime - searchImprovement, searchImprovement, options, guide);
        plan.solveMs = millisecondsSince(solveStart);
        plan.rawLength = totalLength(plan.segments);
        if (options.shortcut && !plan.segments.empty())
        {
            CurvePathShortcutter shortcutter(plan.setup->getSpaceInformation());
            shortcutter.setReversingCosts({plan.planner->getReverseWeight(), plan.planner->getCuspPenalty()});
            plan.segments = postProcessed(
                [&](const auto &budget)
                {
                    // Each stretch of one direction on its own, then what crosses the cusps between them.
                    return shortcutter.shortcutAcrossCusps(
                        processPerStretch(plan.segments,
                                          [&](const auto &stretch) { return shortcutter.shortcut(stretch, budget); }),
                        budget);
                },
                options.shortcutTimeLimit, ptc, plan.shortcutMs);
        }
        if (options.optimize && !plan.segments.empty())
        {
            CurvePathOptimizer optimizer(plan.setup->getSpaceInformation());
            // A free end curvature only where the path's end is the goal's: a stretch processed on its
            // own ends (or, reversed, starts) at a cusp, whose curvature the next stretch shares.
            optimizer.setFreeEndCurvature(goalAdmitsAnyCurvature(*plan.setup) && !hasCusp(plan.segments));
            plan.segments = postProcessed(
                [&](const auto &budget) {
                    return processPerStretch(plan.segments,
                                             [&](const auto &stretch) { return optimizer.optimize(stretch, budget); });
                },
                options.optimizeTimeLimit, ptc, plan.optimizeMs);
        }
        if (plan.segments.empty())
            plan.status = ScenarioPlanStatus::NoPath;
        plan.length = totalLength(plan.segments);
        return plan;
    }

    ScenarioPlan planScenario(const Scenario &scenario, double timeLimit, const ScenarioPlanningOptions &options)
    {
        return planScenario(
            scenario, [timeLimit] { return ompl::base::timedPlannerTerminationCondition(timeLimit); }, options);
    }
} // namespace lastmile
