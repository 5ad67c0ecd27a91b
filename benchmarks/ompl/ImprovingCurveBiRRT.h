#pragma once

#include <optional>
#include <vector>

#include <ompl/base/Planner.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::bench
{
    /**
     * \brief lastmile's default planning pipeline, as `lastmile plan` runs it, as a planner for
     * ompl::tools::Benchmark: planScenario() with defaultQualityOptions() (CurveBiRRT's first path
     * improved for DEFAULT_IMPROVEMENT_SHARE of the budget by restarted anytime searches, then
     * CurvePathShortcutter and CurvePathOptimizer on every stretch of one direction, so cusps stay
     * cusps), all within the one termination condition solve() is given.
     *
     * planScenario() plans the scenario of setScenario() on a setup of its own, made inside solve() and
     * so within the budget. The problem definition's start and goal are not read: the caller gives this
     * planner a SpaceInformation made for the same scenario (makeScenarioSetup()). The final path goes to
     * the problem definition as the states of its segments' junctions in that space; the first path's
     * cost goes to its intermediate-solution callback (without states) when the first search finds it.
     */
    class ImprovingCurveBiRRT : public ompl::base::Planner
    {
    public:
        /** \e budget (s) sizes the improvement as `lastmile plan --time-limit budget` does. */
        ImprovingCurveBiRRT(const ompl::base::SpaceInformationPtr &si, double budget);

        /** \brief The scenario the next solve() plans. */
        void setScenario(const Scenario &scenario) { scenario_ = scenario; }
        /** \brief The first search's seed (restarts take the next ones, as planScenario() does). */
        void setSeed(unsigned int seed) { seed_ = seed; }

        /** \throws ompl::Exception when no scenario is set */
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        void clear() override;

        /** \brief The final path of the last solve() (empty unless it was solved). */
        const std::vector<CurveSegment> &solutionSegments() const { return plan_.segments; }
        /** \brief The tree nodes of the last solve()'s first search. */
        unsigned long nodeCount() const { return nodes_; }
        /** \brief What the last solve()'s planScenario() returned, without its setup and planner (lengths
            before and after the post-processing, the time of each step). */
        const ScenarioPlan &lastPlan() const { return plan_; }

    private:
        /** The segments' junction states in this planner's space, as a path for the problem definition. */
        ompl::base::PathPtr pathOf(const std::vector<CurveSegment> &segments) const;
        void reportFirstSolution(double cost) const;

        double budget_;
        std::optional<Scenario> scenario_;
        unsigned int seed_{1};
        ScenarioPlan plan_;
        unsigned long nodes_{0};
    };
} // namespace lastmile::bench
