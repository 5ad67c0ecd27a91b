#pragma once

#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

namespace lastmile::bench
{
    /**
     * \brief OMPL's RRTConnect followed by PathSimplifier::simplify() (what SimpleSetup::simplifySolution()
     * runs) within the same termination condition, so planning and simplifying share one time budget.
     * The first, unsimplified solution is reported to the problem definition's intermediate-solution
     * callback when it is found; the problem definition then holds the simplified path.
     */
    class SimplifyingRRTConnect : public ompl::geometric::RRTConnect
    {
    public:
        explicit SimplifyingRRTConnect(const ompl::base::SpaceInformationPtr &si) : ompl::geometric::RRTConnect(si)
        {
            setName("RRTConnect_simplify");
        }

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override
        {
            const ompl::base::PlannerStatus status = ompl::geometric::RRTConnect::solve(ptc);
            if (status != ompl::base::PlannerStatus::EXACT_SOLUTION)
                return status;
            auto *path = pdef_->getSolutionPath()->as<ompl::geometric::PathGeometric>();
            reportFirstSolution(*path);
            ompl::geometric::PathSimplifier(si_, pdef_->getGoal()).simplify(*path, ptc);
            return status;
        }

    private:
        void reportFirstSolution(ompl::geometric::PathGeometric &path) const
        {
            const auto &callback = pdef_->getIntermediateSolutionCallback();
            if (!callback)
                return;
            std::vector<const ompl::base::State *> states(path.getStates().begin(), path.getStates().end());
            callback(this, states, ompl::base::Cost(path.length()));
        }
    };
} // namespace lastmile::bench
