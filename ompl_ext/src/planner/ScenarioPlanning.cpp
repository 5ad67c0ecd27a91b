#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"

#include <chrono>
#include <memory>
#include <optional>

#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"
#include "lastmile/ompl_ext/planner/CurvePathOptimizer.h"
#include "lastmile/ompl_ext/planner/CurvePathShortcutter.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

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

        void reportSolutions(ompl::base::ProblemDefinition &pdef, const std::function<void(double)> &onSolution)
        {
            if (onSolution)
                pdef.setIntermediateSolutionCallback(
                    [onSolution](const ompl::base::Planner *, const std::vector<const ompl::base::State *> &,
                                 const ompl::base::Cost cost) { onSolution(cost.value()); });
        }
    } // namespace

    ScenarioPlanningOptions defaultQualityOptions(double improvementTime)
    {
        ScenarioPlanningOptions options;
        options.improvementTime = improvementTime;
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
        plan.planner->setImprovementTime(options.improvementTime);
        plan.setup->setOptimizationObjective(objectiveFor(plan.setup->getSpaceInformation(), options));
        plan.setup->setup();
        reportSolutions(*plan.setup->getProblemDefinition(), options.onSolution);

        const ompl::base::PlannerTerminationCondition ptc = stop();
        const auto solveStart = std::chrono::steady_clock::now();
        plan.status = scenarioPlanStatus(plan.setup->solve(searchCondition(ptc, *plan.planner, options)));
        plan.solveMs = millisecondsSince(solveStart);
        if (!plan.solved())
            return plan;
        plan.segments = plan.planner->solutionSegments();
        plan.rawLength = totalLength(plan.segments);
        if (options.shortcut && !plan.segments.empty())
        {
            const CurvePathShortcutter shortcutter(plan.setup->getSpaceInformation());
            plan.segments = postProcessed(
                [&](const auto &budget)
                {
                    return processPerStretch(plan.segments, [&](const auto &stretch)
                                             { return shortcutter.shortcut(stretch, budget); });
                },
                options.shortcutTimeLimit, ptc, plan.shortcutMs);
        }
        if (options.optimize && !plan.segments.empty())
        {
            const CurvePathOptimizer optimizer(plan.setup->getSpaceInformation());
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
