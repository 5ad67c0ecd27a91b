#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/PathNode.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"

namespace lastmile
{
    /**
     * \brief CurveBiRRT's choice of a library entry (a table curve) to grow a node with: the paper's
     * choice for an extension towards a sample and the fallbacks, the first curve of a two-step
     * connection and the next step of a steering connection. Each entry is used at most once per node:
     * the node's bit set of tried entries (UsedEntries) is skipped.
     *
     * Errors: none is thrown after construction; a choice that finds no entry returns none()
     * (the library's size).
     */
    class CurveEntrySelector
    {
    public:
        /** \brief Bit set of the library entries already tried from a node (empty: none). */
        using UsedEntries = std::vector<std::uint64_t>;

        explicit CurveEntrySelector(std::shared_ptr<const CurveLibrary> library);

        /** \brief What a choice returns when no entry qualifies: the library's size. */
        std::size_t none() const { return library_->size(); }
        const CurveLibrary &library() const { return *library_; }

        static bool isUsed(const UsedEntries &used, std::size_t entry);
        void markUsed(UsedEntries &used, std::size_t entry) const;

        /**
         * \brief The paper's choice: the unused entry of \e cell whose end heading points most directly
         * at \e rel (the sample in the node's driving frame); ties go to the straighter end.
         */
        std::size_t bestCellEntry(const UsedEntries &used, const CurveEntryRange &cell, const Pose2 &rel) const;
        /** \brief The unused entry of curvature \e level ending nearest \e aim (node frame). */
        std::size_t nearestLevelEntry(const UsedEntries &used, int level, const Eigen::Vector2d &aim) const;
        /**
         * \brief First curve of a two-step connection from a node on table level \e level to \e target (in the
         * node's driving frame, \e distance and \e bearing away): an unused entry of the rings closer than
         * \e distance in the bearing's direction, ending between the table's smallest radius and
         * \e maxEndDistance from the target, with the heading change a curve through both would naturally
         * have (score below TWO_STEP_MAX_SCORE).
         */
        std::size_t twoStepEntry(const UsedEntries &used, int level, const PathNode &target, const Pose2 &relTarget,
                                 double distance, double bearing, double maxEndDistance) const;
        /**
         * \brief Next step of a steering connection from \e from to \e to: the unused entry of from's level
         * whose end sees \e to best for a direct curve (near, ahead, with the natural heading change).
         */
        std::size_t steerEntry(const UsedEntries &used, const PathNode &from, const PathNode &to) const;
        /**
         * \brief A turning step: the unused entry of curvature \e level whose heading change is nearest to
         * \e turn (rad, in the node's driving frame), ends straighter preferred (a cusp after the step keeps
         * the end curvature): score |turn - dtheta| + |kappaF| / kmax; ties go to the smaller index.
         */
        std::size_t turnEntry(const UsedEntries &used, int level, double turn) const;
        /** \brief relativePose(end pose of \e entry, \e target), with the end heading's cos/sin cached. */
        Pose2 relativeToEntryEnd(std::size_t entry, const Pose2 &target) const;

        /** \brief A two-step connection's first curve is taken only when it scores below this, rad. */
        static constexpr double TWO_STEP_MAX_SCORE = 0.3;

    private:
        std::shared_ptr<const CurveLibrary> library_;
        double turnRadius_;               ///< 1 / kmax of the library's vehicle, m
        double maxCurvature_;             ///< kmax, 1/m
        std::vector<double> entryEndCos_; ///< cos of each entry's end heading
        std::vector<double> entryEndSin_;
    };
} // namespace lastmile
