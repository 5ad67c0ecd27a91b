#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/planner/CurvePathValidation.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /**
     * \brief Smooths a lastmile path by moving its interior junction states (x, y, theta, kappa) to
     * minimise
     *
     *     J = length + w_rate * int (dkappa/ds)^2 ds + w_clear * int max(0, margin - clearance)^2 ds,
     *
     * with the cubic-curvature boundary-value curve (CurveSolver) between consecutive junctions: the
     * step after CurvePathShortcutter. Every curve runs from one junction's curvature to the next's, so
     * the path is curvature-continuous (G2) at every junction; a junction move whose curves do not
     * exist or break |kappa| or |dkappa/ds| anywhere is rejected. The first and the last state are kept
     * exactly, except that with setFreeEndCurvature() the last state's curvature is optimised too (its
     * pose kept): a goal that admits any curvature within the limit need not end the path in a hook
     * towards the curvature of the goal sample the planner reached (a last window whose result with the
     * free end is rejected is solved again with the end kept).
     *
     * Junctions are the path's curve starts (consecutive pieces of one split curve are one curve),
     * with more at piece ends on curves longer than getMaxJunctionSpacing(). They are solved in overlapping windows
     * of at most getWindowJunctions() free junctions, the window's end junctions fixed, swept over the
     * path up to getPasses() times. Each window is one Ceres problem (per curve CurveLengthCost,
     * CurvatureRateCost, ClearanceCost and CurvatureLimitCost, a stiff penalty that keeps the iterates
     * inside the limits; derivatives by forward differences through the curve solve;
     * Levenberg-Marquardt). A window's result is kept only when its curves are feasible and valid
     * (CurvePathValidation, as the shortcutter validates) and J over the window decreases; otherwise
     * the way there halved is tried, then the window stays as it was. Before it is returned the whole
     * result is validated again (CurvePathValidation::pathValid()) and compared with the input by J:
     * when it is invalid or not better, the input is returned. When \e ptc fires, the window being
     * solved is dropped and the windows kept so far are the result.
     *
     * The clearance is the footprint's signed clearance (CollisionWorld::clearance()) in the world the
     * CurveMotionValidator checks with (the SpaceInformation's FootprintValidityChecker's), or a
     * function set by setClearanceFunction(); with neither the clearance term is 0. Output pieces are
     * cut by splitCurve() shorter than getMaxPieceLength(), as the planner's and the shortcutter's are.
     * No randomness: the same input and settings give the same path unless \e ptc cuts the work short.
     */
    class CurvePathOptimizer
    {
    public:
        /** \brief Signed clearance of the footprint at a pose, m (> 0 free, <= 0 in collision). */
        using ClearanceFunction = std::function<double(const Pose2 &)>;

        /** \throws ompl::Exception when the space is not a CurvatureStateSpace */
        explicit CurvePathOptimizer(const ompl::base::SpaceInformationPtr &si);

        /**
         * \brief The optimised path; \e path itself when it is empty, has no interior junction, nothing
         * better and valid is found, or \e ptc fires before the first window is done.
         */
        std::vector<CurveSegment> optimize(
            const std::vector<CurveSegment> &path,
            const ompl::base::PlannerTerminationCondition &ptc = ompl::base::plannerNonTerminatingCondition()) const;

        /**
         * \brief J of \e path (see the class): length, the exact curvature-rate integral of every segment,
         * and the clearance deficit sampled every CLEARANCE_SPACING of arc length.
         */
        double objective(const std::vector<CurveSegment> &path) const;

        /** \brief Arc-length spacing of the clearance samples, m. */
        static constexpr double CLEARANCE_SPACING = 1.0;

        /** \brief Clearance below which the clearance term grows, m; default 0.3 (a third of the car's half width). */
        void setClearanceMargin(double margin);
        double getClearanceMargin() const { return clearanceMargin_; }

        /** \brief w_clear, 1/m^2 (J in m); default 1: a 0.3 m deficit over 5 m costs 0.45 m. */
        void setClearanceWeight(double weight);
        double getClearanceWeight() const { return clearanceWeight_; }

        /** \brief w_rate, m^4 (J in m); default 150: a rate of 0.05 1/m^2 over 10 m costs 3.75 m. */
        void setCurvatureRateWeight(double weight);
        double getCurvatureRateWeight() const { return curvatureRateWeight_; }

        /** \brief Ceres iterations per window at most; default 20. */
        void setMaxIterations(unsigned int iterations);
        unsigned int getMaxIterations() const { return maxIterations_; }

        /** \brief Passes of windows over the path at most (each on the previous result, while one improves); default 2.
         */
        void setPasses(unsigned int passes) { passes_ = passes; }
        unsigned int getPasses() const { return passes_; }

        /** \brief Free junctions per window at most (>= 1); default 8. */
        void setWindowJunctions(unsigned int junctions);
        unsigned int getWindowJunctions() const { return windowJunctions_; }

        /**
         * \brief Arc length of the input between two junctions at most (as far as its pieces allow), m;
         * default 2 car lengths. A longer curve of the input gets junctions at the ends of some of its
         * pieces (on the curve, so the optimisation starts from the input itself), for room to move.
         */
        void setMaxJunctionSpacing(double length);
        double getMaxJunctionSpacing() const { return maxJunctionSpacing_; }

        /** \brief Pieces of an output curve are shorter than this, m; default 0.75 car lengths (as the planner's). */
        void setMaxPieceLength(double length);
        double getMaxPieceLength() const { return maxPieceLength_; }

        /** \brief Optimise the last state's curvature too (its pose kept exactly); default false (the last state
            kept exactly). For a goal that admits any curvature within the limit (PoseGoalRegion). */
        void setFreeEndCurvature(bool free) { freeEndCurvature_ = free; }
        bool getFreeEndCurvature() const { return freeEndCurvature_; }

        /** \brief Where the clearance comes from instead of the world; an empty function restores the world. */
        void setClearanceFunction(ClearanceFunction clearance) { clearanceFunction_ = std::move(clearance); }

    private:
        /** The path as junctions and, between junctions k and k + 1, the pieces of one curve (gaps[k]). */
        struct JunctionPath
        {
            std::vector<PathNode> junctions;
            std::vector<std::vector<CurveSegment>> gaps;
        };

        /** \e path cut at its curve starts and wherever a gap would be longer than the junction spacing. */
        JunctionPath junctionPath(const std::vector<CurveSegment> &path) const;
        /** The pieces of all gaps in order, s counted on from \e s0. */
        static std::vector<CurveSegment> joined(const JunctionPath &path, double s0);

        /** One pass of windows over \e path (\e improved: one was kept); false when \e ptc fired. */
        bool sweep(JunctionPath &path, const ompl::base::PlannerTerminationCondition &ptc, bool &improved) const;
        /**
         * Optimises junctions first + 1 .. last - 1 of \e path, and junction last's curvature when
         * \e lastCurvatureFree (\e improved: the result was kept); false when \e ptc fired.
         */
        bool optimizeWindow(JunctionPath &path, std::size_t first, std::size_t last, bool lastCurvatureFree,
                            const ompl::base::PlannerTerminationCondition &ptc, bool &improved) const;
        /** The solved junctions of a window; false when \e ptc fired (\e junctions then unchanged). */
        bool solveWindow(std::vector<PathNode> &junctions, bool lastCurvatureFree,
                         const ompl::base::PlannerTerminationCondition &ptc) const;
        /** The valid pieces of the curves through \e junctions (gap by gap); false when one is infeasible or invalid.
         */
        bool validGaps(const std::vector<PathNode> &junctions, std::vector<std::vector<CurveSegment>> &gaps) const;
        /** J of the pieces of \e gaps. */
        double gapsObjective(const std::vector<std::vector<CurveSegment>> &gaps) const;

        ompl::base::SpaceInformationPtr si_;
        const CurvatureStateSpace *space_;
        CurvePathValidation validation_;
        ClearanceFunction clearanceFunction_;
        double clearanceMargin_{0.3};
        double clearanceWeight_{1.0};
        double curvatureRateWeight_{150.0};
        unsigned int maxIterations_{20};
        unsigned int windowJunctions_{8};
        unsigned int passes_{2};
        bool freeEndCurvature_{false};
        double maxPieceLength_;
        double maxJunctionSpacing_;
    };
} // namespace lastmile
