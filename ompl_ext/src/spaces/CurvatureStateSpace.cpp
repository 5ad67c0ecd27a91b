#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <ompl/base/ProjectionEvaluator.h>

#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        CurveSolverOptions solverOptionsFor(const VehicleParams &vehicle)
        {
            if (!std::isfinite(vehicle.maxCurvature) || !(vehicle.maxCurvature > 0.0))
                throw std::invalid_argument("CurvatureStateSpace: vehicle max_curvature must be a positive number");
            if (std::isnan(vehicle.maxCurvatureRate) || !(vehicle.maxCurvatureRate > 0.0))
                throw std::invalid_argument("CurvatureStateSpace: vehicle max_curvature_rate must be positive");
            CurveSolverOptions options;
            options.maxCurvature = vehicle.maxCurvature;
            options.maxCurvatureRate = vehicle.maxCurvatureRate;
            return options;
        }
    } // namespace

    CurvatureStateSpace::CurvatureStateSpace(const VehicleParams &vehicle)
        : vehicle_(vehicle), solver_(solverOptionsFor(vehicle))
    {
        setName("Curvature" + getName());
        type_ = ob::STATE_SPACE_TYPE_COUNT + 71; // any id unused by OMPL's own spaces
        addSubspace(std::make_shared<ob::SE2StateSpace>(), 1.0);
        auto kappa = std::make_shared<ob::RealVectorStateSpace>(1);
        kappa->setBounds(-vehicle.maxCurvature, vehicle.maxCurvature);
        // Only the weight of the compound's unused default distance; distance() is overridden.
        addSubspace(kappa, 1.0);
        lock();
    }

    void CurvatureStateSpace::setBounds(const ob::RealVectorBounds &bounds)
    {
        as<ob::SE2StateSpace>(0)->setBounds(bounds);
    }

    void CurvatureStateSpace::setBounds(const Bounds &b)
    {
        ob::RealVectorBounds bounds(2);
        bounds.setLow(0, b.xmin);
        bounds.setLow(1, b.ymin);
        bounds.setHigh(0, b.xmax);
        bounds.setHigh(1, b.ymax);
        setBounds(bounds);
    }

    const ob::RealVectorBounds &CurvatureStateSpace::getBounds() const
    {
        return as<ob::SE2StateSpace>(0)->getBounds();
    }

    CurveSolverResult CurvatureStateSpace::connect(const PathNode &from, const PathNode &to) const
    {
        const Pose2 rel = relativePose(from.pose, to.pose);
        return solver_.solve(from.kappa, to.kappa, rel.x, rel.y, normalizeAngle(rel.theta));
    }

    CurveSolverResult CurvatureStateSpace::connect(const ob::State *from, const ob::State *to) const
    {
        return connect(toNode(from), toNode(to));
    }

    CurveSolverResult CurvatureStateSpace::connectBackwards(const PathNode &from, const PathNode &to) const
    {
        CurveSolverResult res = connect(to, from);
        if (res.converged())
            res.curve = backwardsCurve(res.curve);
        return res;
    }

    CurveSolverResult CurvatureStateSpace::connectEitherWay(const PathNode &from, const PathNode &to,
                                                            bool &reverse) const
    {
        reverse = false;
        CurveSolverResult res = connect(from, to);
        if (!reversing_)
            return res;
        // Both may join the states (a short reversed edge, and a forward loop round to the point behind):
        // the shorter one is the motion, as a planner's edge between nearby states is the short curve.
        CurveSolverResult back = connectBackwards(from, to);
        if (!back.converged() || (res.converged() && !(back.curve.length() < res.curve.length())))
            return res;
        reverse = true;
        return back;
    }

    double CurvatureStateSpace::forwardDistanceEstimate(const PathNode &from, const PathNode &to) const
    {
        return forwardDistanceEstimate(from, to, true);
    }

    double CurvatureStateSpace::forwardDistanceEstimate(const PathNode &from, const PathNode &to,
                                                        bool behindPenalty) const
    {
        const Pose2 rel = relativePose(from.pose, to.pose);
        const double d = std::hypot(rel.x, rel.y);
        const double dtheta = std::abs(normalizeAngle(rel.theta));
        const double bearing = d > 0.0 ? std::abs(std::atan2(rel.y, rel.x)) : 0.0;
        double estimate = d * (dtheta * dtheta / 5.0 + 1.0) + 2.0 * dtheta / 5.0;
        if (behindPenalty)
            estimate += 2.0 * std::max(0.0, bearing - M_PI / 2.0) / vehicle_.maxCurvature;
        if (std::isfinite(vehicle_.maxCurvatureRate))
            estimate += std::abs(to.kappa - from.kappa) / vehicle_.maxCurvatureRate;
        return estimate;
    }

    bool CurvatureStateSpace::nearlyEqual(const PathNode &a, const PathNode &b)
    {
        return std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y) <= EQUAL_STATE_TOLERANCE &&
               std::abs(normalizeAngle(b.pose.theta - a.pose.theta)) <= EQUAL_STATE_TOLERANCE &&
               std::abs(b.kappa - a.kappa) <= EQUAL_STATE_TOLERANCE;
    }

    double CurvatureStateSpace::distance(const ob::State *state1, const ob::State *state2) const
    {
        const PathNode from = toNode(state1), to = toNode(state2);
        bool reverse = false;
        const CurveSolverResult res = connectEitherWay(from, to, reverse);
        if (res.converged())
            return res.curve.length();
        // Equal states up to rounding: the "target behind" penalty (2 (|beta| - pi/2) / kmax, 4 pi m
        // for kmax = 0.25) would turn a 1e-12 m step back into a long way round; without it the
        // estimate is below 2e-9 m + |dkappa| / rate, so distance() goes to 0 as the states converge.
        return forwardDistanceEstimate(from, to, !nearlyEqual(from, to));
    }

    void CurvatureStateSpace::interpolate(const ob::State *from, const ob::State *to, double t, ob::State *state) const
    {
        // The ends exactly, whatever the branch below would round them to (as OMPL's own spaces).
        if (t <= 0.0)
        {
            copyState(state, from);
            return;
        }
        if (t >= 1.0)
        {
            copyState(state, to);
            return;
        }
        PathNode a = toNode(from);
        const PathNode b = toNode(to);
        const CurveSolverResult res = connectEitherWay(a, b, a.reverse);
        if (res.converged())
        {
            fromNode(advanceAlongCurve(a, res.curve, t * res.curve.length()), state);
            return;
        }
        // Fallback (no forward curve): SE(2) interpolation, kappa linear.
        CompoundStateSpace::interpolate(from, to, t, state);
    }

    double CurvatureStateSpace::getMaximumExtent() const
    {
        const ob::RealVectorBounds &b = getBounds();
        const double diagonal = std::hypot(b.high[0] - b.low[0], b.high[1] - b.low[1]);
        const double rateTerm =
            std::isfinite(vehicle_.maxCurvatureRate) ? 2.0 * vehicle_.maxCurvature / vehicle_.maxCurvatureRate : 0.0;
        // Estimate: d (pi^2/5 + 1) + 2 pi/5 + pi / kmax + rate term; pi^2/5 + 1 < 3 < 6.
        return 6.0 * diagonal + 2.0 * M_PI / 5.0 + M_PI / vehicle_.maxCurvature + rateTerm;
    }

    void CurvatureStateSpace::sanityChecks() const
    {
        const double zero = std::numeric_limits<double>::epsilon();
        const double eps = 1e-6; // the solver's endpoint tolerance is 1e-8
        unsigned int flags = ~0u;
        flags &= ~STATESPACE_DISTANCE_SYMMETRIC;
        flags &= ~STATESPACE_TRIANGLE_INEQUALITY;
        // As for OMPL's Reeds-Shepp space. The flag's end checks (t = 0, t = 1) pass; its continued
        // interpolation does not: between random states the connecting curve may not exist (fallback
        // interpolation) or a re-solve from an intermediate state may pick another curve.
        flags &= ~STATESPACE_INTERPOLATION;
        StateSpace::sanityChecks(zero, eps, flags);
    }

    ob::State *CurvatureStateSpace::allocState() const
    {
        auto *state = new StateType();
        allocStateComponents(state);
        return state;
    }

    void CurvatureStateSpace::freeState(ob::State *state) const
    {
        CompoundStateSpace::freeState(state);
    }

    void CurvatureStateSpace::registerProjections()
    {
        registerDefaultProjection(std::make_shared<ob::SubspaceProjectionEvaluator>(this, 0));
    }

    PathNode CurvatureStateSpace::toNode(const ob::State *state)
    {
        const auto *s = state->as<StateType>();
        PathNode node;
        node.pose = s->pose();
        node.kappa = s->getKappa();
        return node;
    }

    void CurvatureStateSpace::fromNode(const PathNode &node, ob::State *state)
    {
        auto *s = state->as<StateType>();
        // OMPL's SO(2) bounds are [-pi, pi); lastmile's normalizeAngle() gives (-pi, pi]: map pi to -pi.
        Pose2 pose = node.pose;
        pose.theta = normalizeAngle(pose.theta);
        if (pose.theta >= M_PI)
            pose.theta = -M_PI;
        s->setPose(pose);
        s->setKappa(node.kappa);
    }

    const CurvatureStateSpace *curvatureStateSpaceOf(const ob::SpaceInformationPtr &si, const std::string &who)
    {
        const auto *space = si ? dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()) : nullptr;
        if (!space)
            throw std::invalid_argument(who + ": needs a lastmile::CurvatureStateSpace");
        return space;
    }
} // namespace lastmile
