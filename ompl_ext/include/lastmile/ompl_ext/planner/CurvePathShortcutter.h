#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/objectives/ReversingLengthObjective.h"
#include "lastmile/ompl_ext/planner/CurvePathValidation.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /**
     * \brief Shortens a lastmile path by replacing runs of its edges with single cubic-curvature
     * curves (the boundary-value problem between two of its vertices), as OMPL's PathSimplifier
     * shortcuts geometric paths, but keeping what the timing layer and a car need: every replacement
     * starts and ends at existing vertices with their heading AND curvature, so the path stays
     * curvature-continuous, forward-only and within |kappa| and |dkappa/ds|; it is cut into equal
     * pieces shorter than maxPieceLength (splitCurve), as the planner's connections are.
     *
     * Greedy and deterministic (no randomness): from the first vertex, the farthest later vertex
     * within maxShortcutLength of path arc length whose curve is feasible, strictly shorter than the
     * stretch it replaces and valid (CurvePathValidation: the CurveMotionValidator along the curve, every
     * piece vertex through SpaceInformation::isValid(), and a motion validator of the application's own
     * for every piece, as CurveBiRRT checks its edges); then on from there. Repeated for up to passes() passes
     * while the path gets shorter. The first vertex is kept exactly; a replaced stretch ends within the
     * curve solver's tolerance (1e-8 m, 1e-8 rad; its curvature exactly) of the vertex it joins, which
     * for the last stretch is the path's end.
     *
     * The result is no longer what CurveBiRRT's trees hold (getPlannerData()); call it on
     * CurveBiRRT::solutionSegments(). Used by `lastmile plan --shortcut`.
     */
    class CurvePathShortcutter
    {
    public:
        /** \throws ompl::Exception when the space is not a CurvatureStateSpace */
        explicit CurvePathShortcutter(const ompl::base::SpaceInformationPtr &si);

        /**
         * \brief The shortened path; \e segments unchanged when nothing is shorter, when it is empty, or
         * as far as \e ptc let the work go (checked before every candidate curve).
         */
        std::vector<CurveSegment> shortcut(
            const std::vector<CurveSegment> &segments,
            const ompl::base::PlannerTerminationCondition &ptc = ompl::base::plannerNonTerminatingCondition()) const;

        /**
         * \brief The path with runs of edges that hold a cusp replaced by single curves driven either way
         * (forward, or backwards when the space reverses) wherever that lowers
         * ReversingLengthObjective::routeCost() under reversingCosts(): a cusp the route does not need is
         * driven out, one a curve can put somewhere cheaper moves there. What shortcut() cannot do on a
         * reversing path, whose stretches it shortens one by one. Greedy and deterministic like shortcut(), with
         * the same checks; every curve starts and ends with its vertices' curvature, so the path stays
         * curvature-continuous through the cusps it keeps or makes. A path without cusps is returned unchanged.
         */
        std::vector<CurveSegment> shortcutAcrossCusps(
            const std::vector<CurveSegment> &segments,
            const ompl::base::PlannerTerminationCondition &ptc = ompl::base::plannerNonTerminatingCondition()) const;
        /** \brief What reversed metres and cusps cost in shortcutAcrossCusps(); default ReversingCosts{}.
            \throws std::invalid_argument when a cost is out of range (ReversingLengthObjective::requireValid) */
        void setReversingCosts(const ReversingCosts &costs);
        const ReversingCosts &getReversingCosts() const { return costs_; }
        /** \brief Longest stretch of the path (arc length) one curve may replace, m; default 15 car lengths. */
        void setMaxShortcutLength(double length);
        double getMaxShortcutLength() const { return maxShortcutLength_; }

        /** \brief Pieces of a replacement curve are shorter than this, m; default 0.75 car lengths (as the planner's).
         */
        void setMaxPieceLength(double length);
        double getMaxPieceLength() const { return maxPieceLength_; }

        /** \brief Passes over the path at most (each on the previous result); default 3. */
        void setPasses(unsigned int passes) { passes_ = passes; }
        unsigned int getPasses() const { return passes_; }

    private:
        /** Gives the pieces that replace the edges from vertex i to vertex j, \e stretch m of path (true), or
            false. */
        using Replacer =
            std::function<bool(std::size_t i, std::size_t j, double stretch, std::vector<CurveSegment> &pieces)>;
        /** From the first vertex, the farthest later vertex within maxShortcutLength that \e replace joins,
            then on from there; true when something was replaced. */
        bool greedyPass(std::vector<CurveSegment> &segments, const ompl::base::PlannerTerminationCondition &ptc,
                        const Replacer &replace) const;
        /** One greedy pass; true when something was replaced. */
        bool shortcutOnce(std::vector<CurveSegment> &segments,
                          const ompl::base::PlannerTerminationCondition &ptc) const;

        /** One greedy pass of shortcutAcrossCusps(); true when something was replaced. */
        bool shortcutCuspsOnce(std::vector<CurveSegment> &segments,
                               const ompl::base::PlannerTerminationCondition &ptc) const;
        /** The pieces of the curve from \e from to \e to if it is feasible, shorter than \e stretch and valid. */
        bool replacement(const PathNode &from, const PathNode &to, double stretch,
                         std::vector<CurveSegment> &pieces) const;
        /** The pieces of the cheapest valid curve from \e from to \e to driven either way whose cost with the
            cusps it makes at its ends (\e before: the direction of the edge before it, if any; \e after:
            that of the edge after it) is below \e budget. */
        bool crossingReplacement(const PathNode &from, const PathNode &to, const std::optional<bool> &before,
                                 const std::optional<bool> &after, double budget,
                                 std::vector<CurveSegment> &pieces) const;

        const CurvatureStateSpace *space_;
        CurvePathValidation validation_;
        double maxShortcutLength_;
        double maxPieceLength_;
        unsigned int passes_{3};
        ReversingCosts costs_;
    };
} // namespace lastmile
