#include "lastmile/ompl_ext/planner/TreeConnector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "PlanarNorm.h"
#include "lastmile/ompl_ext/curves/CurveSolver.h"
#include "lastmile/ompl_ext/planner/BestByScore.h"
#include "lastmile/ompl_ext/planner/CurveEntrySelector.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace lastmile
{
    namespace
    {
        /** Connection candidates solved per new node: bounds the cost of an iteration. */
        constexpr int MAX_CONNECTION_ATTEMPTS = 8;
        /** Rough-condition factor: a curve of length about d turns by at most about kmax d. */
        constexpr double CLOSE_TURN_FACTOR = 0.7;
        /** Nearest nodes of the other tree that the two-curve connection modes are tried on. */
        constexpr std::size_t MAX_CONNECTION_CANDIDATES = 12;
        /** A direct connection curve may be this many connection radii long (then it is split). */
        constexpr double LINK_LENGTH_FACTOR = 1.5;
        /** Table steps of a steering connection (the new node's tree grows towards the other node's pose). */
        constexpr int STEER_STEPS = 4;
        /** Other-tree nodes (Euclidean nearest) among which the steering connection picks its target. */
        constexpr std::size_t STEER_CANDIDATES = 8;
        /** Shortest chord (m) of a mid-state connection: closer pairs are left to the direct curve. */
        constexpr double MID_STATE_MIN_CHORD = 1.0;
        /** A mid-state connection's chord stays below this fraction of two car lengths (each half below one). */
        constexpr double MID_STATE_MAX_CHORD_FRACTION = 0.95;
        /** Shortest link (m) the rough conditions accept: below it the pair is at the same point. */
        constexpr double MIN_LINK_DISTANCE = 1e-6;
    } // namespace

    PathNode TreeConnector::frameOf(const Motion *m, const Motion *x) const
    {
        return CurveBiRRT::drivingFrame(m->tag, reverse_, x);
    }

    bool TreeConnector::turnAllowsLink(double dtheta, double dkappa, double maxLength) const
    {
        const VehicleParams &v = planner_.space_->vehicle();
        return dtheta <= planner_.connectionMaxAngle_ && dtheta <= v.maxCurvature * maxLength &&
               dkappa <= v.maxCurvatureRate * maxLength;
    }

    bool TreeConnector::solveLink(const PathNode &from, const PathNode &to, double maxLength,
                                  CubicCurvatureCurve &curve, int *solves) const
    {
        const VehicleParams &v = planner_.space_->vehicle();
        // Rough conditions (necessary ones only): the target ahead, a heading change and a bearing that
        // a curve at most maxLength long can turn through, and a curvature change the rate limit allows.
        // Close pairs are only connectable when nearly aligned: |dtheta| and |bearing| scale with d.
        // The tests that need no rotation come first (most pairs a dense tree offers fail them, and the
        // frame's sincos was a tenth of the planner's time); the bearing's limit is tested last, and
        // without atan2 for a target abeam or behind (same decisions in any order: no side effects).
        const double dtheta = std::abs(angleDifference(to.pose.theta, from.pose.theta));
        if (!turnAllowsLink(dtheta, std::abs(to.kappa - from.kappa), maxLength))
            return false;
        const Pose2 rel = relativePose(from.pose, to.pose);
        const double d = planarNorm(rel.x, rel.y);
        if (!(d > MIN_LINK_DISTANCE) || d >= maxLength || dtheta > CLOSE_TURN_FACTOR * v.maxCurvature * d)
            return false;
        const double bearingLimit = std::min(
            {planner_.connectionMaxAngle_, v.maxCurvature * maxLength, CLOSE_TURN_FACTOR * v.maxCurvature * d});
        if (rel.x <= 0.0 && bearingLimit < 0.5 * M_PI) // |atan2(y, x)| >= pi/2 for x <= 0
            return false;
        if (std::abs(std::atan2(rel.y, rel.x)) > bearingLimit)
            return false;
        if (!guessWithinLimits(from.kappa, to.kappa, rel))
            return false;
        if (solves)
            ++*solves;
        const CurveSolverResult res = planner_.space_->connect(from, to);
        if (!res.feasible() || !(res.curve.length() < maxLength))
            return false;
        curve = res.curve;
        return true;
    }

    bool TreeConnector::guessWithinLimits(double kappa0, double kappaF, const Pose2 &rel) const
    {
        // Most pairs that pass the rough conditions have no feasible curve, and each costs a Newton solve
        // (a few iterations, each integrating the curve). The solver's closed-form initial guess says so
        // first: a pair whose guess exceeds a limit by connection_guess_factor is not solved.
        const double factor = planner_.connectionGuessFactor_;
        if (!(factor > 0.0))
            return true;
        const VehicleParams &v = planner_.space_->vehicle();
        double guess[3];
        CurveSolver::initialGuess(kappa0, kappaF, rel.x, rel.y, normalizeAngle(rel.theta), guess);
        if (!(guess[2] > 0.0)) // the solver starts only from a positive length
            return false;
        const CubicCurvatureCurve curve = CubicCurvatureCurve::fromKnots(kappa0, guess[0], guess[1], kappaF, guess[2]);
        return curve.maxAbsCurvature() <= factor * v.maxCurvature &&
               curve.maxAbsCurvatureRate() <= factor * v.maxCurvatureRate;
    }

    double TreeConnector::maxLinkLength() const
    {
        // A connection may be longer than the car: it is split into pieces (every edge of the path stays
        // shorter than the car), and a longer curve turns and changes curvature more gently.
        return std::max(planner_.space_->vehicle().length, LINK_LENGTH_FACTOR * planner_.connectionRadius_);
    }

    void TreeConnector::nearestNodes(Motion *m, const Tree &other, std::size_t k, std::vector<Motion *> &nodes)
    {
        NearestQuery &q = lastNearest_;
        const bool same = q.m == m && q.id == m->id && q.tree == other.get() && q.treeSize == other->size();
        if (!same || (k > q.k && q.nodes.size() == q.k))
        {
            other->nearestK(m, k, q.nodes);
            q = NearestQuery{m, m->id, other.get(), other->size(), k, std::move(q.nodes)};
        }
        nodes.assign(q.nodes.begin(), q.nodes.begin() + static_cast<std::ptrdiff_t>(std::min(k, q.nodes.size())));
    }

    void TreeConnector::prefetchNearestNodes(Motion *m, const Tree &other)
    {
        std::vector<Motion *> unused;
        nearestNodes(m, other, std::max(MAX_CONNECTION_CANDIDATES, STEER_CANDIDATES), unused);
    }

    void TreeConnector::forgetNearestNodes()
    {
        lastNearest_ = NearestQuery{};
    }

    void TreeConnector::addToOwnTree(Motion *child)
    {
        (child->tag == CurveBiRRT::GOAL_TREE_TAG ? planner_.tGoal_ : planner_.tStart_)->add(child);
        ++planner_.nodes_;
    }

    bool TreeConnector::connect(Motion *m, Tree &other)
    {
        if (other->size() == 0)
            return false;
        for (bool backwards : planner_.directions())
        {
            reverse_ = backwards;
            const bool joined = connectOneWay(m, other);
            reverse_ = false;
            if (joined)
                return true;
        }
        return false;
    }

    bool TreeConnector::connectOneWay(Motion *m, Tree &other)
    {
        const PathNode X = frameOf(m, m);
        const std::vector<Motion *> nbrs = connectionCandidates(m, other, X);
        int solves = 0;
        for (std::size_t k = 0; k < nbrs.size() && solves < MAX_CONNECTION_ATTEMPTS; ++k)
        {
            Motion *o = nbrs[k];
            const PathNode Y = frameOf(m, o);
            if (connectDirectly(m, o, X, Y, solves))
                return true;
            // The two-curve ways cost far more than a direct try: only for the nearest candidates.
            if (k >= MAX_CONNECTION_CANDIDATES)
                continue;
            if (connectViaMidState(m, o, X, Y) || connectInTwoSteps(m, o, X, Y, solves))
                return true;
        }
        return false;
    }

    std::vector<TreeConnector::Motion *> TreeConnector::connectionCandidates(Motion *m, Tree &other, const PathNode &X)
    {
        // Two queries, not one over the two-step radius, which in a dense tree returns thousands of nodes
        // that are never tried.
        const double radius = planner_.connectionRadius_;
        const double twoStepRadius = radius + planner_.library_->config().maxRadius;
        std::vector<Motion *> nbrs;
        nearestNodes(m, other, MAX_CONNECTION_CANDIDATES, nbrs);
        while (!nbrs.empty() && planner_.motionDistance(m, nbrs.back()) > twoStepRadius)
            nbrs.pop_back();
        if (nbrs.size() < MAX_CONNECTION_CANDIDATES || planner_.motionDistance(m, nbrs.back()) > radius)
            return nbrs;
        // Beyond the nearest ones only direct links are tried, and solveLink() rejects a pair whose turn
        // cannot be linked before anything else (and before counting a solve): such nodes are left out of
        // the query before it sorts (same candidates in the same order otherwise; in a dense tree most of
        // the thousands within the radius face the wrong way).
        const bool goalSide = CurveBiRRT::flipsFrame(m->tag, reverse_);
        const double maxLength = maxLinkLength();
        std::vector<Motion *> rest;
        other->nearestR(m, radius, rest,
                        [&](const Motion *o)
                        {
                            const double theta =
                                goalSide ? normalizeAngle(o->node.pose.theta + M_PI) : o->node.pose.theta;
                            const double dkappa = std::abs((goalSide ? -o->node.kappa : o->node.kappa) - X.kappa);
                            return turnAllowsLink(std::abs(angleDifference(theta, X.pose.theta)), dkappa, maxLength) &&
                                   std::find(nbrs.begin(), nbrs.end(), o) == nbrs.end();
                        });
        nbrs.insert(nbrs.end(), rest.begin(), rest.end());
        return nbrs;
    }

    bool TreeConnector::connectDirectly(Motion *m, Motion *o, const PathNode &X, const PathNode &Y, int &solves)
    {
        if (planner_.motionDistance(m, o) > planner_.connectionRadius_)
            return false;
        CubicCurvatureCurve link;
        return solveLink(X, Y, maxLinkLength(), link, &solves) && planner_.finishLink(m, o, link, reverse_);
    }

    bool TreeConnector::connectViaMidState(Motion *m, Motion *o, const PathNode &X, const PathNode &Y)
    {
        // Each half needs half the turning, which makes far more pairs connectable than one curve.
        const VehicleParams &v = planner_.space_->vehicle();
        const double maxAngle = planner_.connectionMaxAngle_;
        const Pose2 rel = relativePose(X.pose, Y.pose);
        const double d = planarNorm(rel.x, rel.y);
        if (d < MID_STATE_MIN_CHORD || d >= 2.0 * v.length * MID_STATE_MAX_CHORD_FRACTION)
            return false;
        const double bearing = std::atan2(rel.y, rel.x);
        const double dth = normalizeAngle(rel.theta);
        if (std::abs(bearing) > maxAngle || std::abs(dth) > maxAngle)
            return false;
        // Mid heading candidates: chord direction, pushed away from the mean end heading (S-curves).
        const double meanEnd = 0.5 * dth;
        const double headings[] = {bearing, bearing + 0.5 * (bearing - meanEnd), 0.5 * (bearing + meanEnd),
                                   bearing + (bearing - meanEnd)};
        const double curvatures[] = {0.0, 0.5 * (X.kappa + Y.kappa)};
        CubicCurvatureCurve c1, c2;
        for (double h : headings)
            for (double km : curvatures)
            {
                PathNode M;
                M.pose = compose(X.pose, Pose2{0.5 * rel.x, 0.5 * rel.y, h});
                M.kappa = km;
                if (!solveLink(X, M, v.length, c1) || !solveLink(M, Y, v.length, c2))
                    continue;
                // M joins m's tree; then the second curve is the link.
                Motion *mid = planner_.makeChild(m, c1, M, reverse_);
                if (!mid)
                    continue;
                addToOwnTree(mid);
                return planner_.finishLink(mid, o, c2, reverse_);
            }
        return false;
    }

    bool TreeConnector::connectInTwoSteps(Motion *m, Motion *o, const PathNode &X, const PathNode &Y, int &solves)
    {
        const CurveEntrySelector &entries = *planner_.entries_;
        const CurveLibrary &lib = entries.library();
        if (lib.exactCurvatureLevel(X.kappa) < 0)
            return false;
        const Pose2 relY = relativePose(X.pose, Y.pose);
        const double bearing = std::atan2(relY.y, relY.x);
        if (std::abs(bearing) > planner_.connectionMaxAngle_)
            return false;
        const std::size_t best =
            entries.twoStepEntry(m->usedFor(reverse_), lib.nearestCurvatureLevel(X.kappa), Y, relY,
                                 planner_.motionDistance(m, o), bearing, planner_.connectionRadius_);
        if (best == entries.none())
            return false;
        entries.markUsed(m->usedFor(reverse_), best);
        const CurveEntry &e = lib.entry(best);
        PathNode E = curveEnd(X, e.curve());
        E.kappa = e.kappaF;
        E.s = 0.0;
        ++solves;
        CubicCurvatureCurve link;
        if (!solveLink(E, Y, planner_.space_->vehicle().length, link))
            return false;
        Motion *mid = planner_.makeChild(m, e.curve(), E, reverse_);
        if (!mid)
            return false;
        addToOwnTree(mid);
        return planner_.finishLink(mid, o, link, reverse_);
    }

    bool TreeConnector::steerConnect(Motion *m, Tree &other)
    {
        // Trees that meet with incompatible headings have no direct curve between their nearby nodes.
        if (other->size() == 0 || planner_.library_->exactCurvatureLevel(m->node.kappa) < 0)
            return false;
        const double turnRadius = 1.0 / planner_.space_->vehicle().maxCurvature;
        std::vector<Motion *> nbrs;
        nearestNodes(m, other, STEER_CANDIDATES, nbrs);
        ScoredItem<Motion *> target = nothingChosen<Motion *>(nullptr);
        bool targetBackwards = false;
        for (bool backwards : planner_.directions())
        {
            reverse_ = backwards;
            const PathNode X = frameOf(m, m);
            const auto poseDistance = [&](const Motion *cand)
            {
                const Pose2 rel = relativePose(X.pose, frameOf(m, cand).pose);
                return planarNorm(rel.x, rel.y) +
                       turnRadius * (std::abs(std::atan2(rel.y, rel.x)) + std::abs(normalizeAngle(rel.theta)));
            };
            // Both directions alike, as in the exploration's reach: with the reversed one weighted by
            // reverse_weight, the trees of a dead end were seldom steered to join by reversing.
            ScoredItem<Motion *> best = bestByScore(nbrs, nothingChosen<Motion *>(nullptr), poseDistance);
            if (best.item && (!target.item || best.score < target.score))
            {
                target = best;
                targetBackwards = backwards;
            }
        }
        // (Steering the other tree's node towards m as well was measured: no better, slower.)
        reverse_ = targetBackwards;
        const bool joined = target.item && steerTowards(m, target.item);
        reverse_ = false;
        return joined;
    }

    bool TreeConnector::steerTowards(Motion *m, Motion *o)
    {
        const CurveEntrySelector &entries = *planner_.entries_;
        const PathNode Y = frameOf(m, o);
        Tree &other = m->tag == CurveBiRRT::GOAL_TREE_TAG ? planner_.tStart_ : planner_.tGoal_;
        Motion *c = m;
        CubicCurvatureCurve link;
        for (int step = 0; step < STEER_STEPS; ++step)
        {
            const PathNode from = frameOf(m, c);
            const std::size_t best = entries.steerEntry(c->usedFor(reverse_), from, Y);
            if (best == entries.none())
                return false;
            entries.markUsed(c->usedFor(reverse_), best);
            const CurveEntry &e = entries.library().entry(best);
            PathNode end = curveEnd(from, e.curve());
            end.kappa = e.kappaF;
            end.s = 0.0;
            if (planner_.isDuplicate(c, end, reverse_))
                return false;
            Motion *child = planner_.makeChild(c, e.curve(), end, reverse_);
            if (!child)
                return false;
            addToOwnTree(child);
            planner_.updateClosestPair(child, other);
            c = child;
            if (solveLink(end, Y, maxLinkLength(), link) && planner_.finishLink(c, o, link, reverse_))
                return true;
        }
        return false;
    }
} // namespace lastmile
