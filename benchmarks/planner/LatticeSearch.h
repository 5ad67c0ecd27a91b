#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::bench
{
    /** \brief The lattice's resolution and the search's limits. */
    struct LatticeSearchOptions
    {
        double cell{0.25};
        int headings{64};
        int perCell{1};
        double timeLimit{120.0};
        double goalLink{12.0}; ///< goal connections are tried from nodes this close to the goal, m
        /** Only the connection to the exact goal pose with curvature 0 ends the search (the goal tree's root). */
        bool exactGoal{false};
        double weight{1.0}; ///< f = g + weight h: 1 is A*, larger finds paths sooner
    };

    /** \brief What latticeSearch() found. */
    struct LatticeSearchResult
    {
        std::string status; ///< found, exhausted, timeout
        std::size_t expansions{0};
        std::size_t nodes{0};
        std::size_t collisionChecks{0};
        double seconds{0.0};
        double length{0.0};
        std::string validation; ///< "ok" or the first failed check
        std::string end;        ///< "exact" (the goal pose, curvature 0) or "region" (inside the tolerances)
        std::vector<CurveSegment> path;
    };

    /**
     * \brief A forward, curvature-continuous path for \e sc's car from the planner's own table curves,
     * by a resolution-limited lattice search.
     *
     * Search: A* (g = driven length, h = straight-line distance to the goal) over continuous states
     * (x, y, theta, kappa) with duplicate detection on a lattice of cells (x, y on a square grid, theta in
     * equal bins, kappa = the table's curvature levels, which every table curve ends on exactly). A cell
     * holds at most perCell states (the first ones generated); a curve whose end falls in a full cell is
     * not even collision checked. Motion primitives: every table entry of the node's curvature level (the
     * planner's extend step: the table cell curves from CurveLibrary, driven from the node with
     * curveEnd()), plus, from nodes near the goal, the boundary-value curve (CurveSolver via
     * CurvatureStateSpace::connect) to the exact goal pose with curvature 0, split like the planner's long
     * connections into pieces shorter than 0.75 car lengths. Validity exactly as the planner: the
     * SpaceInformation's FootprintValidityChecker at the end state and CurveMotionValidator::checkCurve()
     * along the curve (three circles vs the FCL CollisionWorld, proven spacing, 5 cm margin).
     *
     * Outcomes: found (the path is re-validated end to end: every edge with checkCurve() and isValid(),
     * OMPL's PathGeometric::check() through the motion validator, distance 0 to the goal region, and an
     * independent check: the exact car rectangle against every obstacle every 2 cm, limits, continuity,
     * forward, ends; so a found path proves feasibility), exhausted (the open list ran empty: every cell
     * reachable at this resolution was expanded; evidence, not proof, of infeasibility, since states are
     * pruned by cell) or timeout (after timeLimit s).
     */
    LatticeSearchResult latticeSearch(const Scenario &sc, const LatticeSearchOptions &opt);
} // namespace lastmile::bench
