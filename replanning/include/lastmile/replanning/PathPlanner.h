#pragma once

#include <functional>
#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::replanning
{
    /** \brief The loop's share of a planning budget for the improvement after the first path (see
        ReplanningConfig::improvementShare). */
    constexpr double LOOP_IMPROVEMENT_SHARE = 0.25;

    /** \brief One path search the loop asks for. */
    struct PathRequest
    {
        /** The static problem: the loop's map with the start where the car is (or will be) and the
            stopped tracks and motion corridor added as static obstacles. */
        Scenario problem;
        /** Planning budget, s: of the planning thread's CPU time (threadCpuTimeBudget(), the default) or
            counted in work (workBudget(), the simulator's). */
        double timeLimit{0.0};
        /** A fresh, reproducible, non-zero seed per request. */
        unsigned int seed{1};
        /** The planner's first path as found (ReplanningConfig::firstSolution); else improved for at most
            improvementShare of the budget, then shortened, all within the budget. */
        bool firstSolution{false};
        /** The improvement's objective (ReplanningConfig::objective). */
        std::string objective{"length"};
        /** ReplanningConfig::improvementShare. */
        double improvementShare{LOOP_IMPROVEMENT_SHARE};
    };

    /** \brief A path search's answer. */
    struct PlannedPath
    {
        ScenarioPlanStatus status{ScenarioPlanStatus::NoPath};
        /** From the requested start into the goal region; used only when status is Solved. */
        std::vector<CurveSegment> segments;

        bool found() const { return status == ScenarioPlanStatus::Solved && !segments.empty(); }
    };

    /**
     * \brief The path planner the loop calls: for the first path and the drive-off check on the
     * caller's thread, for a replan on the loop's background thread (ReplanningLoop's threading
     * contract). It must not throw for a problem it cannot use (answer NoPath) and must be safe to call
     * on another thread than the one that made it; it gets copies only.
     */
    using PathPlanner = std::function<PlannedPath(const PathRequest &)>;

    /**
     * \brief Makes a request's termination condition, once its search is set up; called on the planning
     * thread. It ends the search and then the shortcut (which runs in what is left of it).
     */
    using PlanningBudget = std::function<ompl::base::PlannerTerminationCondition(const PathRequest &)>;

    /** \brief threadCpuTimeBudget()'s wall-time cap, in multiples of its CPU-time budget. */
    constexpr double WALL_TIME_CAP = 10.0;

    /**
     * \brief The clock budget, for a robot: timeLimit s of the calling thread's CPU time, not wall time
     * (on a loaded machine a wall-time budget left the search a fraction of its iterations, and the
     * same seed found a path or not depending on the load), and at most WALL_TIME_CAP times it of wall
     * time. A search that runs to it does as many iterations as the host's speed allows.
     */
    PlanningBudget threadCpuTimeBudget();

    /**
     * \brief Work per second of budget in workBudget(): checks of the termination condition, which
     * CurveBiRRT makes once per iteration and the shortcut once per candidate curve. About what
     * threadCpuTimeBudget() gives a Release build on a 2-core x86-64 host (CurveBiRRT's iterations per
     * CPU second in searches that ran to their budget: 28 000 to 31 000 in most, up to 80 000 where
     * iterations are cheap).
     */
    constexpr double WORK_CHECKS_PER_SECOND = 30000.0;

    /** \brief workBudget()'s wall-time safety cap, in multiples of the request's timeLimit: far beyond a
        sanitizer build's or a loaded host's slow-down, so that the counted work is what ends a search. */
    constexpr double WORK_WALL_TIME_CAP = 200.0;

    /**
     * \brief The counted budget, for simulation: a request's timeLimit s become round(timeLimit *
     * \e checksPerSecond) checks of the condition (at least one), so that a search and its shortcut
     * do the same work, and a seed gives the same path, on any host and in any build. The wall-time
     * cap (WORK_WALL_TIME_CAP times timeLimit) only keeps a stuck host from hanging; a search it ends
     * is reported with OMPL_WARN, since it is no longer reproducible.
     */
    PlanningBudget workBudget(double checksPerSecond = WORK_CHECKS_PER_SECOND);

    /**
     * \brief CurveBiRRT through planScenario() within \e budget: the first path, or (the default) the
     * first path improved until improvementShare of the budget has passed since it was found, then
     * shortened in what is left. A problem that cannot be set up (a start pose out of bounds, say) is NoPath.
     */
    PathPlanner curveBiRRTPlanner(PlanningBudget budget);

    /** \brief The default planner: CurveBiRRT within threadCpuTimeBudget(). */
    PathPlanner curveBiRRTPlanner();
} // namespace lastmile::replanning
