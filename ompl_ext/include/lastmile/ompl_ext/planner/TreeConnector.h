#pragma once

#include <cstddef>
#include <vector>

#include "lastmile/core/PathNode.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"

namespace lastmile
{
    /**
     * \brief The ways CurveBiRRT joins its two trees after a new node m: from m to the other tree's nodes
     * within the connection radius (nearest first, at most MAX_CONNECTION_ATTEMPTS boundary-value
     * solves, a pair solved only when the solver's guess is within connection_guess_factor of the
     * limits), a direct curve solved online; for the nearest candidates also two curves through a free
     * state near the chord's middle, and a table curve followed by a solved one; and when none joins, a
     * steering connection (RRT-Connect's "connect" for a car): m's tree grows a few table curves towards
     * the pose of the best-placed nearby node of the other tree, trying the direct curve after each.
     *
     * Every curve is solved in m's driving frame (flipped for the goal tree, where a curve from
     * flipped(m) to flipped(o) is, reversed, the forward curve from o to m). The trees grow through
     * the planner (CurveBiRRT::makeChild(), CurveBiRRT::finishLink(), which checks the joining curve
     * and records the solution).
     *
     * With the planner's reversing on, every way is tried forward first and then backwards (the curves
     * solved in the other frame, CurveBiRRT::drivingFrame()); the steering connection takes the direction
     * whose target is better placed (a reversed one weighted by the reverse weight).
     *
     * Errors: none is thrown; each way returns true when it joined the trees, false otherwise
     * (nothing fits, a curve is infeasible or invalid).
     */
    class TreeConnector
    {
    public:
        using Motion = CurveBiRRT::Motion;
        using Tree = CurveBiRRT::Tree;

        /** \e planner must outlive the connector (the planner owns it). */
        explicit TreeConnector(CurveBiRRT &planner) : planner_(planner) {}

        /** \brief Direct, mid-state and two-step connections from the new node \e m to \e other. */
        bool connect(Motion *m, Tree &other);
        /** \brief The steering connection from \e m towards the best-placed of other's nodes near it. */
        bool steerConnect(Motion *m, Tree &other);

        /** \brief The rough conditions on a link's turn: heading change \e dtheta, curvature change \e dkappa. */
        bool turnAllowsLink(double dtheta, double dkappa, double maxLength) const;
        /**
         * \brief The connecting curve from \e from to \e to when the rough conditions hold and it is feasible
         * and shorter than \e maxLength; counts a solve in \e solves (when not null).
         */
        bool solveLink(const PathNode &from, const PathNode &to, double maxLength, CubicCurvatureCurve &curve,
                       int *solves = nullptr) const;
        /**
         * \brief False when the boundary-value solver's initial guess for the curve from curvature \e kappa0 to
         * the pose \e rel (in the start's frame) with curvature \e kappaF exceeds the curvature or the rate limit
         * by more than the planner's connection_guess_factor (0: always true).
         */
        bool guessWithinLimits(double kappa0, double kappaF, const Pose2 &rel) const;
        /** \brief Longest direct connection curve (split into pieces shorter than the car), m. */
        double maxLinkLength() const;

        /**
         * \brief The \e k nodes of \e other nearest to \e m, nearest first (the tree's nearestK()). The last
         * answer is kept: the steps after a new node (closest pair, connection, steering) ask the same tree
         * about the same node, and the k nearest are a prefix of the k' > k nearest (ties go in insertion
         * order), so one query serves them while the tree is unchanged (same size: trees only grow).
         */
        void nearestNodes(Motion *m, const Tree &other, std::size_t k, std::vector<Motion *> &nodes);
        /** \brief One query of other's nodes near \e m, as many as the steps after m's creation ask for. */
        void prefetchNearestNodes(Motion *m, const Tree &other);
        /** \brief Drop the kept answer (the planner's clear(): motion ids restart). */
        void forgetNearestNodes();

    private:
        /** \brief \e x's node in the frame of \e m's tree's curves in the direction being tried. */
        PathNode frameOf(const Motion *m, const Motion *x) const;
        /** \brief connect() in the direction being tried. */
        bool connectOneWay(Motion *m, Tree &other);
        /**
         * \brief other's nodes to try, nearest first: the MAX_CONNECTION_CANDIDATES nearest within the
         * two-step reach (all ways), then the rest within the connection radius whose turn allows a link
         * (direct curves only).
         */
        std::vector<Motion *> connectionCandidates(Motion *m, Tree &other, const PathNode &X);
        /** \brief One curve X -> Y when o lies within the connection radius. */
        bool connectDirectly(Motion *m, Motion *o, const PathNode &X, const PathNode &Y, int &solves);
        /** \brief Two curves X -> M -> Y through a free state M near the middle of the chord. */
        bool connectViaMidState(Motion *m, Motion *o, const PathNode &X, const PathNode &Y);
        /** \brief A table curve from X whose end is well placed for a solved curve to Y, then that curve. */
        bool connectInTwoSteps(Motion *m, Motion *o, const PathNode &X, const PathNode &Y, int &solves);
        /** \brief Grow m's tree up to STEER_STEPS table curves towards o's pose, trying the link after each. */
        bool steerTowards(Motion *m, Motion *o);
        /** \brief m's tree grows by \e child (already checked): added, counted. */
        void addToOwnTree(Motion *child);

        CurveBiRRT &planner_;
        /** The direction being tried: true while connect() or steerConnect() tries backwards. */
        bool reverse_{false};
        /** The last nearestNodes() query and its answer. */
        struct NearestQuery
        {
            const Motion *m{nullptr};
            unsigned long id{0};
            const void *tree{nullptr};
            std::size_t treeSize{0};
            std::size_t k{0};
            std::vector<Motion *> nodes;
        } lastNearest_;
    };
} // namespace lastmile
