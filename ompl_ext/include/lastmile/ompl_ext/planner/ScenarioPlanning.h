#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/PlannerStatus.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/FreeSpaceRoute.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    /** \brief How a scenario's path search ended. */
    enum class ScenarioPlanStatus
    {
        Solved,       ///< a path from the start into the goal region
        Timeout,      ///< no path within the termination condition
        InvalidStart, ///< the start is in collision, out of bounds or beyond max_curvature
        InvalidGoal,  ///< the goal pose is in collision or out of bounds
        NoPath,       ///< any other end (the planner aborted, or reported a path it did not return)
    };

    /** \brief "solved", "timeout", "invalid_start", "invalid_goal", "no_path". */
    const char *toString(ScenarioPlanStatus status);

    /** \brief The status of an OMPL planner's answer: EXACT_SOLUTION, TIMEOUT, INVALID_START and
        INVALID_GOAL by name, everything else NoPath. */
    ScenarioPlanStatus scenarioPlanStatus(const ompl::base::PlannerStatus &status);

    /** \brief Makes the search's termination condition; called once the setup is ready, so that a
        budget starts with the search (ompl::base::timedPlannerTerminationCondition, say). */
    using TerminationConditionFactory = std::function<ompl::base::PlannerTerminationCondition()>;

    /** \brief Makes a user's own optimisation objective for the setup's SpaceInformation. */
    using ObjectiveFactory =
        std::function<ompl::base::OptimizationObjectivePtr(const ompl::base::SpaceInformationPtr &)>;

    /**
     * \brief The settings of one planScenario() call. Default-constructed: the paper's first path, as
     * firstSolution(); defaultQualityOptions() makes the improved and shortened path the CLI and the
     * replanning loop use by default.
     */
    struct ScenarioPlanningOptions
    {
        /** CurveBiRRT's seed (0: OMPL's global seeding, see CurveBiRRT). */
        unsigned int seed{1};
        /** CurveBiRRT's sampling: "gmm" (the paper's mixture) or "random". */
        std::string sampling{"gmm"};
        /** How long the first path is improved, s (0: the first path): CurveBiRRT's improvement_time, or with
            \e restartShare the time of the restarts too. */
        double improvementTime{0.0};
        /**
         * With a finite \e improvementTime, in (0, 1]: each search improves its path (CurveBiRRT's anytime
         * mode) for this share of \e improvementTime, and new searches (a second CurveBiRRT, its trees
         * cleared for each, the next seed) start while the improvement time lasts; the route of the lowest cost is
         * kept. A search's trees improve the route they found; a fresh search finds another, so restarts escape a long
         * first route. 0, an infinite \e improvementTime or an \e improvementStop: the first search improves for all of
         * it.
         */
        double restartShare{0.0};
        /**
         * With restarts: the routes of the searches are compared by cost x (1 + this x their curvature sign changes)
         * (curvatureSignChanges()), so of two routes of nearly the same cost the one that weaves less is kept. 0: by
         * cost alone.
         */
        double restartWiggleCost{0.0};
        /**
         * In [0, 1]: the guided searches (see \e guidedSearches) draw this share of their samples that are not the
         * mixture's around the shortest free-space route of the footprint centre (FreeSpaceRoute, computed once,
         * within the budget; RouteGuideSampler), the rest as the paper. The route leads a search into the
         * homotopy class of the shortest path instead of the one its luck finds. 0, no route, or a car that may
         * reverse (the route is a forward car's): the paper's sampling.
         */
        double routeBias{0.0};
        /** With \e routeBias: the first this many searches are guided, counting the first search and then the
            restarts in order (EVERY_SEARCH: all of them). */
        unsigned int guidedSearches{0};
        /** The free-space route's grid cell side, m (FreeSpaceRoute). */
        double routeResolution{FreeSpaceRoute::DEFAULT_RESOLUTION};
        /** Shorten the path with CurvePathShortcutter after the search. */
        bool shortcut{false};
        /** The shortcut's own budget, s of wall time from the end of the search; 0: it runs under the
            search's termination condition, in what is left of it. */
        double shortcutTimeLimit{0.0};
        /** Smooth the path with CurvePathOptimizer after the search and the shortcut. */
        bool optimize{false};
        /** The optimiser's own budget, s of wall time from the end of the shortcut; 0: it runs under the
            search's termination condition, in what is left of it. */
        double optimizeTimeLimit{0.0};
        /** The objective routes are compared by while improving: a makeObjective() name ("length", "smooth"). */
        std::string objective{"length"};
        /** A user's own objective, used instead of \e objective when set. */
        ObjectiveFactory objectiveFactory;
        /** When set (and improvementTime > 0), the improvement also ends when the condition this makes at
            the first path ends: a budget in the caller's units (a counted work budget in simulation). The
            shortcut then runs in what is left of the search's own condition. */
        TerminationConditionFactory improvementStop;
        /** Called with the cost of the first path and of every better route, as the searches find them. */
        std::function<void(double cost)> onSolution;

        /** \brief The paper's behaviour: the first path as found (no improvement, no shortcut). */
        static ScenarioPlanningOptions firstSolution() { return {}; }
    };

    /** \brief The share of a planning budget the default improvement (with its restarts) takes after the first
        path; the shortcut and the optimiser run in what is left. */
    constexpr double DEFAULT_IMPROVEMENT_SHARE = 0.55;

    /** \brief The share of the improvement time each search of the default improvement takes
        (ScenarioPlanningOptions::restartShare). */
    constexpr double DEFAULT_RESTART_SHARE = 0.25;

    /** \brief The share of the searches' non-mixture samples drawn around the free-space route in the default
        improvement of a finite, positive time (ScenarioPlanningOptions::routeBias; every search guided). */
    constexpr double DEFAULT_ROUTE_BIAS = 0.5;

    /** \brief The share of a route's cost one curvature sign change adds when the default improvement compares its
        searches' routes (ScenarioPlanningOptions::restartWiggleCost). */
    constexpr double DEFAULT_RESTART_WIGGLE_COST = 0.03;

    /** \brief Curvature beyond which a stretch of a path counts as a turn for curvatureSignChanges(), 1/m. */
    constexpr double WIGGLE_CURVATURE = 0.03;

    /** \brief The spacing of curvatureSignChanges()'s samples, m. */
    constexpr double WIGGLE_SPACING = 0.1;

    /**
     * \brief The sign changes of the curvature along \e segments between stretches that curve beyond
     * WIGGLE_CURVATURE (samples every WIGGLE_SPACING m): a path that turns one way round one obstacle and the
     * other way round the next has one.
     */
    int curvatureSignChanges(const std::vector<CurveSegment> &segments);

    /** \brief ScenarioPlanningOptions::guidedSearches for every search. */
    constexpr unsigned int EVERY_SEARCH = std::numeric_limits<unsigned int>::max();

    /**
     * \brief The default path quality: the first path improved for \e improvementTime s, by searches
     * restarted every DEFAULT_RESTART_SHARE of it (each improved in CurveBiRRT's anytime mode; the
     * cheapest route kept; every search guided by the free-space route with DEFAULT_ROUTE_BIAS), or with an infinite \e
     * improvementTime by one search until ScenarioPlanningOptions::improvementStop or the search's condition; then
     * shortened by CurvePathShortcutter and smoothed by CurvePathOptimizer (the end curvature free when the goal admits
     * any). The one place where the default pipeline is made.
     */
    ScenarioPlanningOptions defaultQualityOptions(double improvementTime);

    /** \brief What planScenario() found, with what a picture or a report of the search needs. */
    struct ScenarioPlan
    {
        ScenarioPlanStatus status{ScenarioPlanStatus::NoPath};
        /** The path (shortened and optimised when asked); empty unless status is Solved. */
        std::vector<CurveSegment> segments;
        double routeLength{0.0};     ///< m, the free-space route of a guided search (0: none computed or found)
        double routeMs{0.0};         ///< wall time of the free-space route, within solveMs
        double firstPathLength{0.0}; ///< m, the first search's first path
        double rawLength{0.0};       ///< m, the searches' best route before the shortcut and the optimiser
        double length{0.0};          ///< m, the returned path
        double solveMs{0.0};         ///< wall time of the search
        double shortcutMs{0.0};
        double optimizeMs{0.0};
        /** The setup and its planner after the search (trees, samples, progress properties); with restarts,
            the first search's planner (its first path, trees and counts; the restarts run on another). */
        std::shared_ptr<ompl::geometric::SimpleSetup> setup;
        std::shared_ptr<CurveBiRRT> planner;

        bool solved() const { return status == ScenarioPlanStatus::Solved; }
        const char *statusName() const { return toString(status); }
    };

    /**
     * \brief Plans a path for \e scenario's static problem: makeScenarioSetup(), CurveBiRRT seeded and
     * set up with \e options and their objective, solved until the condition \e stop makes (restarted
     * while options.restartShare asks, see there), then
     * (options.shortcut) shortened by CurvePathShortcutter and (options.optimize) smoothed by
     * CurvePathOptimizer (the last state's curvature free when the goal is a PoseGoalRegion, which admits
     * any). Moving obstacles are not part of the problem.
     * \throws std::exception when the setup cannot be built (std::invalid_argument from
     *         makeScenarioSetup(), for an unknown sampling or objective name, a routeBias outside [0, 1] or a
     *         routeResolution that is not a positive number, ompl::Exception from OMPL)
     */
    ScenarioPlan planScenario(const Scenario &scenario, const TerminationConditionFactory &stop,
                              const ScenarioPlanningOptions &options = ScenarioPlanningOptions());

    /** \brief planScenario() within \e timeLimit s of wall time (the shortcut and the optimiser in what is
        left of it). */
    ScenarioPlan planScenario(const Scenario &scenario, double timeLimit,
                              const ScenarioPlanningOptions &options = ScenarioPlanningOptions());
} // namespace lastmile
