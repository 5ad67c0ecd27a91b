#pragma once

#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>

namespace lastmile
{
    /**
     * \brief The cubic-curvature motion model for OMPL's control planners (SST, KPIECE, ...).
     *
     * State space: CurvatureStateSpace. Control space: a 3-D RealVectorControlSpace whose values are
     * the curvature coefficients (a, b, c). Applying control u for duration d from state x drives the
     * curve kappa(s) = kappa_x + a s + b s^2 + c s^3 for s in [0, d]: the duration is the arc length
     * (time at unit speed). The move is advanceAlongCurve(), the same function the CurveBiRRT extend
     * step uses. A control held for several propagation steps restarts the polynomial at each step
     * from the curvature reached (piecewise-cubic curvature, continuous at the steps). Curvature is
     * not clamped: states beyond kmax are rejected by the FootprintValidityChecker. Forward only:
     * canPropagateBackward() is false and a non-positive duration leaves the state unchanged.
     */
    class CurveStatePropagator : public ompl::control::StatePropagator
    {
    public:
        /** \throws std::invalid_argument unless \e si uses a CurvatureStateSpace and a 3-D real-vector control space */
        explicit CurveStatePropagator(const ompl::control::SpaceInformationPtr &si);

        void propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                       ompl::base::State *result) const override;

        bool canPropagateBackward() const override { return false; }
    };
} // namespace lastmile
