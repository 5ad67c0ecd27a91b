#include "lastmile/ompl_ext/spaces/CurveStatePropagator.h"

#include <cmath>
#include <stdexcept>

#include <ompl/control/spaces/RealVectorControlSpace.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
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
        if (!(duration > 0.0) || !std::isfinite(duration) || !std::isfinite(u[0]) || !std::isfinite(u[1]) ||
            !std::isfinite(u[2]) || !std::isfinite(start.kappa))
        {
            si_->copyState(result, state);
            return;
        }
        const CubicCurvatureCurve curve(start.kappa, u[0], u[1], u[2], duration);
        CurvatureStateSpace::fromNode(curveEnd(start, curve), result);
    }
} // namespace lastmile
