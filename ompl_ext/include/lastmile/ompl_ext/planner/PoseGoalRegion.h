#pragma once

#include <atomic>

#include <ompl/base/goals/GoalSampleableRegion.h>

#include "lastmile/core/PathNode.h"

namespace lastmile
{
    /**
     * \brief The scenario's goal for a CurvatureStateSpace: positions within \e positionTolerance of the
     * goal position and headings within \e headingTolerance of the goal heading, any curvature.
     *
     * distanceGoal() is max(0, position error - tolerance) + max(0, heading error - tolerance), zero
     * exactly on the region, and the threshold is the smallest positive double, so isSatisfied() holds
     * on the region and nowhere else.
     *
     * sampleGoal() walks a fixed list of region states, the same on every run (no randomness), and
     * starts again after the last:
     * - the goal pose with curvature \e goal.kappa (0 by default: the car arrives driving straight);
     * - the goal pose with curvatures +-i/L kmax, i = 1..L (L = \e curvatureLevels);
     * - the same 2L + 1 curvatures 0.6 \e positionTolerance behind, then ahead of, the goal along its
     *   heading.
     *
     * The m-th curvature of a position (m = 0 for \e goal.kappa, 2i - 1 for +i/L kmax, 2i for -i/L kmax)
     * is moved 0.2 m / (2L + 1) \e positionTolerance further along the heading, so that no two samples
     * share a position: planners break nearest-neighbour ties between co-located roots by memory
     * address, which would make runs differ.
     *
     * A bidirectional planner (CurveBiRRT, RRTConnect) roots a goal tree at each sample it draws, so it
     * can also finish paths that arrive turning or a little short of or beyond the goal pose. The region
     * allows them, and in pocketed goals a single root at curvature 0 cannot be joined
     * (docs/planner.md). \e curvatureLevels = 0 gives the goal pose alone (maxSampleCount() 1: the car
     * must arrive exactly as \e goal says), and so does \e positionTolerance = 0 (the samples could not
     * be apart).
     */
    class PoseGoalRegion : public ompl::base::GoalSampleableRegion
    {
    public:
        /** \brief The default number of curvature levels per sign (the default table's levels). */
        static constexpr unsigned int DEFAULT_CURVATURE_LEVELS = 4;

        /** \throws std::invalid_argument for negative or non-finite tolerances, |goal.kappa| > kmax or a
         * non-CurvatureStateSpace */
        PoseGoalRegion(const ompl::base::SpaceInformationPtr &si, const PathNode &goal, double positionTolerance,
                       double headingTolerance, unsigned int curvatureLevels = DEFAULT_CURVATURE_LEVELS);

        double distanceGoal(const ompl::base::State *st) const override;
        void sampleGoal(ompl::base::State *st) const override;
        unsigned int maxSampleCount() const override;

        /** \brief The \e k-th state of the sample list (k modulo maxSampleCount()). */
        PathNode regionSample(unsigned int k) const;
        /** \brief The next sampleGoal() gives the list's first state again (CurveBiRRT::solve() calls it when
         * its goal tree is empty, so that a solve after clear() draws the same goal roots). */
        void restartSampling() { nextSample_ = 0; }

        const PathNode &goal() const { return goal_; }
        double positionTolerance() const { return positionTolerance_; }
        double headingTolerance() const { return headingTolerance_; }
        unsigned int curvatureLevels() const { return curvatureLevels_; }

    private:
        PathNode goal_;
        double positionTolerance_;
        double headingTolerance_;
        unsigned int curvatureLevels_;
        double maxCurvature_;
        mutable std::atomic<unsigned int> nextSample_{0};
    };
} // namespace lastmile
