#pragma once

#include <functional>
#include <vector>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::replanning
{
    /** \brief One path search the loop asks for. */
    struct PathRequest
    {
        /** The static problem: the loop's map with the start where the car is (or will be) and the
            stopped tracks and motion corridor added as static obstacles. */
        Scenario problem;
        /** Planning budget, s (the default planner: of the planning thread's CPU time). */
        double timeLimit{0.0};
        /** A fresh, reproducible, non-zero seed per request. */
        unsigned int seed{1};
        /** Shorten the path within the same budget (ReplanningConfig::shortcutPaths). */
        bool shortcut{false};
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
     * \brief CurveBiRRT through planScenario(), the default. The budget is the calling thread's CPU time,
     * not wall time: on a loaded machine a wall-time budget left the search a fraction of its
     * iterations, and the same seed found a path or not depending on the load. The search is stopped
     * after WALL_TIME_CAP times the budget of wall time anyway. A problem that cannot be set up (a
     * start pose out of bounds, say) is NoPath.
     */
    PathPlanner curveBiRRTPlanner();

    /** \brief The default planner's wall-time cap, in multiples of its CPU-time budget. */
    constexpr double WALL_TIME_CAP = 10.0;
} // namespace lastmile::replanning
