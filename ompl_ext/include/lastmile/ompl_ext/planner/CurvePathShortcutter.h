#pragma once

#include <memory>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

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
        /** One greedy pass; true when something was replaced. */
        bool shortcutOnce(std::vector<CurveSegment> &segments,
                          const ompl::base::PlannerTerminationCondition &ptc) const;

        /** The pieces of the curve from \e from to \e to if it is feasible, shorter than \e stretch and valid. */
        bool replacement(const PathNode &from, const PathNode &to, double stretch,
                         std::vector<CurveSegment> &pieces) const;

        const CurvatureStateSpace *space_;
        CurvePathValidation validation_;
        double maxShortcutLength_;
        double maxPieceLength_;
        unsigned int passes_{3};
    };
} // namespace lastmile
