#pragma once

#include <string>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "lastmile/core/PathNode.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/VehicleParams.h"
#include "lastmile/ompl_ext/curves/CurveSolver.h"

namespace lastmile
{
    /**
     * \brief The state space (x, y, theta, kappa) of a forward-driving car with continuous curvature:
     * SE(2) plus a bounded curvature kappa in [-kmax, kmax], holding the vehicle's limits (driving
     * backwards too in its reversing mode, setReversing()).
     *
     * The motion between two states is the cubic-curvature curve from the first to the second (the
     * boundary-value problem solved by CurveSolver, from kappa(from) to kappa(to)):
     * - interpolate(from, to, t) is the state at t times that curve's length along it. When the
     *   solver does not converge (e.g. \e to lies behind \e from) it falls back to SE(2)'s
     *   interpolation with kappa linear: such a pair is never an edge of a valid lastmile path (the
     *   motion validator rejects it), so the fallback only has to be well defined.
     *   interpolate() at t <= 0 is \e from and at t >= 1 is \e to, exactly (copies), in both cases.
     * - distance(from, to) is that curve's arc length, so PathGeometric::length() of a lastmile path
     *   is its true driven length (each edge re-solves to the edge's own curve). When no forward curve
     *   exists, it is forwardDistanceEstimate(): the Nagy-Kelly length estimate plus a penalty for
     *   targets behind the car, always at least the straight-line distance; for states equal within
     *   EQUAL_STATE_TOLERANCE (position, wrapped heading and curvature each) the penalty is left out,
     *   so that distance() goes to 0 as two states converge from any direction (a state 1e-12 m
     *   behind another is 1e-12 m away, not a turn around of pi / kmax). The distance is therefore
     *   not symmetric and not a metric (isMetricSpace() is false, so OMPL's planners pick a
     *   non-metric nearest-neighbour structure); it suits nearest-neighbour search for a forward-only
     *   car because it prefers nodes that have the query in front of them. It costs one curve solve
     *   (about a microsecond); CurveBiRRT uses its own cheap Euclidean metric for its trees.
     */
    class CurvatureStateSpace : public ompl::base::CompoundStateSpace
    {
    public:
        /** \brief A state: SE(2) component 0, curvature component 1. */
        class StateType : public ompl::base::CompoundStateSpace::StateType
        {
        public:
            double getX() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getX(); }
            double getY() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getY(); }
            double getYaw() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getYaw(); }
            double getKappa() const { return as<ompl::base::RealVectorStateSpace::StateType>(1)->values[0]; }
            void setX(double x) { as<ompl::base::SE2StateSpace::StateType>(0)->setX(x); }
            void setY(double y) { as<ompl::base::SE2StateSpace::StateType>(0)->setY(y); }
            void setYaw(double yaw) { as<ompl::base::SE2StateSpace::StateType>(0)->setYaw(yaw); }
            void setKappa(double kappa) { as<ompl::base::RealVectorStateSpace::StateType>(1)->values[0] = kappa; }

            Pose2 pose() const { return {getX(), getY(), getYaw()}; }
            void setPose(const Pose2 &p)
            {
                setX(p.x);
                setY(p.y);
                setYaw(p.theta);
            }
        };

        /**
         * \brief A space for \e vehicle (kappa bounded by its max curvature). Position bounds must be set
         * with setBounds() before use. \throws std::invalid_argument for a non-positive or non-finite
         * max curvature or a non-positive curvature-rate limit
         */
        explicit CurvatureStateSpace(const VehicleParams &vehicle);

        const VehicleParams &vehicle() const { return vehicle_; }

        /** \brief Bounds of x and y. */
        void setBounds(const ompl::base::RealVectorBounds &bounds);
        /** \brief Bounds of x and y from a scenario's bounds. */
        void setBounds(const Bounds &bounds);
        const ompl::base::RealVectorBounds &getBounds() const;

        /** \brief The curve solver with the vehicle's limits (its flags report them). */
        const CurveSolver &solver() const { return solver_; }

        /** \brief Solve the boundary-value problem from \e from to \e to (heading change wrapped to (-pi, pi]). */
        CurveSolverResult connect(const PathNode &from, const PathNode &to) const;
        CurveSolverResult connect(const ompl::base::State *from, const ompl::base::State *to) const;

        /**
         * \brief The curve that drives backwards from \e from to \e to (steering curvature over the distance
         * driven, as a reversed CurveSegment holds it): the forward curve from \e to to \e from, read from its
         * end (backwardsCurve()), since driving backwards traces the poses of the forward motion the other way.
         */
        CurveSolverResult connectBackwards(const PathNode &from, const PathNode &to) const;

        /**
         * \brief The motion from \e from to \e to: the forward curve; with reversing() on, the backwards one
         * when no forward curve joins them or it is the shorter (then \e reverse is true). Without reversing
         * exactly connect().
         */
        CurveSolverResult connectEitherWay(const PathNode &from, const PathNode &to, bool &reverse) const;

        /**
         * \brief Whether motions may be driven backwards (default off: a forward-only car). On, distance(),
         * interpolate() and CurveMotionValidator follow the backwards curve between two states that no
         * forward curve joins; a pair that both join is taken forward (the planner's reversed edges are
         * between states no forward curve joins, the usual case for edges shorter than the car).
         */
        void setReversing(bool on) { reversing_ = on; }
        bool reversing() const { return reversing_; }

        /**
         * \brief Length estimate of a forward motion from \e from to \e to that needs no solve: with d the
         * distance, dtheta the wrapped heading change and beta the bearing of \e to seen from \e from,
         * d (dtheta^2/5 + 1) + 2|dtheta|/5 (Nagy and Kelly) + 2 max(0, |beta| - pi/2) / kmax (a target
         * behind needs a turn) + |kappa change| / rate (or 0 with no rate limit). Zero for equal states.
         */
        double forwardDistanceEstimate(const PathNode &from, const PathNode &to) const;

        /**
         * \brief States closer than this in position (m), wrapped heading (rad) and curvature (1/m), each,
         * are equal for distance(): no "target behind" penalty. Far below any planner's resolution and
         * far above the rounding of a pose composed along a curve (about 1e-15 relative).
         */
        static constexpr double EQUAL_STATE_TOLERANCE = 1e-9;

        double distance(const ompl::base::State *state1, const ompl::base::State *state2) const override;
        void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                         ompl::base::State *state) const override;
        bool isMetricSpace() const override { return false; }
        bool hasSymmetricDistance() const override { return false; }
        bool hasSymmetricInterpolate() const override { return false; }
        /**
         * \brief An upper bound of distance(): the solver rejects curves longer than 6 chords, and the
         * estimate is bounded likewise, so 6 times the position diagonal plus the turn and rate terms.
         */
        double getMaximumExtent() const override;

        /**
         * \brief OMPL's generic checks without those that need a metric or a symmetric distance
         * (STATESPACE_DISTANCE_SYMMETRIC, STATESPACE_TRIANGLE_INEQUALITY) and, as OMPL's Reeds-Shepp space,
         * without STATESPACE_INTERPOLATION. Of that flag's checks, the ends (t = 0 gives the first state,
         * t = 1 the second, distance 0) hold and are tested; the third, continued interpolation
         * (interpolate(mid, b, 0.5) == interpolate(a, b, 0.75)), does not: between random states the
         * connecting curve may not exist (fallback interpolation) or a re-solve from the intermediate
         * state may pick another curve.
         */
        void sanityChecks() const override;

        ompl::base::State *allocState() const override;
        void freeState(ompl::base::State *state) const override;
        /** \brief Default projection: the SE(2) component's (x, y). */
        void registerProjections() override;

        /** \brief The state as a PathNode (s = 0). */
        static PathNode toNode(const ompl::base::State *state);
        /** \brief Write pose and curvature of \e node into \e state. */
        static void fromNode(const PathNode &node, ompl::base::State *state);

    private:
        /** \brief forwardDistanceEstimate(), with or without the "target behind" penalty. */
        double forwardDistanceEstimate(const PathNode &from, const PathNode &to, bool behindPenalty) const;
        /** \brief True when \e a and \e b are within EQUAL_STATE_TOLERANCE in position, heading and curvature. */
        static bool nearlyEqual(const PathNode &a, const PathNode &b);

        VehicleParams vehicle_;
        CurveSolver solver_;
        bool reversing_{false};
    };

    /**
     * \brief \e si's state space as a CurvatureStateSpace (for the objectives and validators built on it).
     * \throws std::invalid_argument "<who>: needs a lastmile::CurvatureStateSpace" when it is not one (or si is null)
     */
    const CurvatureStateSpace *curvatureStateSpaceOf(const ompl::base::SpaceInformationPtr &si, const std::string &who);
} // namespace lastmile
