#include "ImprovingCurveBiRRT.h"

#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace ob = ompl::base;

namespace lastmile::bench
{
    namespace
    {
        ob::PlannerStatus plannerStatus(ScenarioPlanStatus status)
        {
            switch (status)
            {
            case ScenarioPlanStatus::Solved:
                return ob::PlannerStatus::EXACT_SOLUTION;
            case ScenarioPlanStatus::Timeout:
                return ob::PlannerStatus::TIMEOUT;
            case ScenarioPlanStatus::InvalidStart:
                return ob::PlannerStatus::INVALID_START;
            case ScenarioPlanStatus::InvalidGoal:
                return ob::PlannerStatus::INVALID_GOAL;
            case ScenarioPlanStatus::NoPath:
                break;
            }
            return ob::PlannerStatus::ABORT;
        }
    } // namespace

    ImprovingCurveBiRRT::ImprovingCurveBiRRT(const ob::SpaceInformationPtr &si, double budget)
        : ob::Planner(si, "CurveBiRRT_improved"), budget_(budget)
    {
        specs_.approximateSolutions = false;
        specs_.optimizingPaths = true;
        specs_.directed = true;
        specs_.canReportIntermediateSolutions = true;
    }

    ob::PlannerStatus ImprovingCurveBiRRT::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        if (!scenario_)
            throw ompl::Exception(getName(), "no scenario set");
        plan_ = ScenarioPlan();
        ScenarioPlanningOptions options = defaultQualityOptions(DEFAULT_IMPROVEMENT_SHARE * budget_);
        options.seed = seed_;
        auto reported = std::make_shared<bool>(false);
        options.onSolution = [this, reported](double cost)
        {
            if (*reported)
                return;
            *reported = true;
            reportFirstSolution(cost);
        };
        plan_ = planScenario(
            *scenario_, [ptc] { return ptc; }, options);
        nodes_ = plan_.planner ? plan_.planner->nodeCount() : 0;
        plan_.planner.reset(); // the trees and the setup are not needed after the run
        plan_.setup.reset();
        if (!plan_.solved())
            return plannerStatus(plan_.status);
        pdef_->addSolutionPath(pathOf(plan_.segments), false, 0.0, getName());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }

    void ImprovingCurveBiRRT::clear()
    {
        ob::Planner::clear();
        plan_ = ScenarioPlan();
        nodes_ = 0;
    }

    ob::PathPtr ImprovingCurveBiRRT::pathOf(const std::vector<CurveSegment> &segments) const
    {
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        ob::State *state = si_->allocState();
        for (const PathNode &node : segmentNodes(segments))
        {
            CurvatureStateSpace::fromNode(node, state);
            path->append(state);
        }
        si_->freeState(state);
        return path;
    }

    void ImprovingCurveBiRRT::reportFirstSolution(double cost) const
    {
        if (const ob::ReportIntermediateSolutionFn &report = pdef_->getIntermediateSolutionCallback())
            report(this, {}, ob::Cost(cost));
    }
} // namespace lastmile::bench
