#include "lastmile/ompl_ext/spaces/CurveStatePropagator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/control/spaces/RealVectorControlSpace.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    namespace
    {
        void setInvalid(ompl::base::State *state)
        {
            const double nan = std::numeric_limits<double>::quiet_NaN();
            auto *s = state->as<CurvatureStateSpace::StateType>();
            s->setX(nan);
            s->setY(nan);
            s->setYaw(nan);
            s->setKappa(nan);
        }
    } // namespace

    CurveStatePropagator::CurveStatePropagator(const ompl::control::SpaceInformationPtr &si)
        : ompl::control::StatePropagator(si)
    {
        if (!dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()))
            throw std::invalid_argument("CurveStatePropagator: the state space must be a CurvatureStateSpace");
        const auto *controls = dynamic_cast<const ompl::control::RealVectorControlSpace *>(si->getControlSpace().get());
        if (!controls || controls->getDimension() != 3)
            throw std::invalid_argument("CurveStatePropagator: the control space must be a 3-D RealVectorControlSpace "
                                        "(a, b, c)");
    }

    void CurveStatePropagator::propagate(const ompl::base::State *state, const ompl::control::Control *control,
                                         double duration, ompl::base::State *result) const
    {
        const double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
        const PathNode start = CurvatureStateSpace::toNode(state);
        // Not a motion: an invalid state rather than a copy of the start (see the class documentation).
        if (!(duration >= 0.0) || !std::isfinite(duration) || !std::isfinite(u[0]) || !std::isfinite(u[1]) ||
            !std::isfinite(u[2]) || !isFinite(start.pose) || !std::isfinite(start.kappa))
        {
            setInvalid(result);
            return;
        }
        if (duration == 0.0)
        {
            si_->copyState(result, state);
            return;
        }
        const CubicCurvatureCurve curve(start.kappa, u[0], u[1], u[2], duration);
        const VehicleParams &vehicle = si_->getStateSpace()->as<CurvatureStateSpace>()->vehicle();
        // Exact maxima over the step (an inf or NaN maximum, from overflowing controls, fails too).
        if (!curveWithinLimits(curve, vehicle))
        {
            setInvalid(result);
            return;
        }
        CurvatureStateSpace::fromNode(curveEnd(start, curve), result);
    }

    ompl::base::RealVectorBounds CurveStatePropagator::rateLimitedControlBounds(const VehicleParams &vehicle,
                                                                                double stepSize)
    {
        if (!std::isfinite(stepSize) || !(stepSize > 0.0))
            throw std::invalid_argument("CurveStatePropagator::rateLimitedControlBounds: step size must be positive "
                                        "and finite");
        const double r = vehicle.maxCurvatureRate;
        if (!std::isfinite(r) || !(r > 0.0))
            throw std::invalid_argument("CurveStatePropagator::rateLimitedControlBounds: the vehicle's "
                                        "max_curvature_rate must be positive and finite");
        const double h = stepSize;
        const double limits[3] = {r / 3.0, r / (6.0 * h), r / (9.0 * h * h)};
        ompl::base::RealVectorBounds bounds(3);
        for (unsigned int i = 0; i < 3; ++i)
        {
            bounds.setLow(i, -limits[i]);
            bounds.setHigh(i, limits[i]);
        }
        return bounds;
    }
} // namespace lastmile
