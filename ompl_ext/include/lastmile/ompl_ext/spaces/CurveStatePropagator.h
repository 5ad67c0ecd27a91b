#pragma once

#include <ompl/base/spaces/RealVectorBounds.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>

#include "lastmile/core/VehicleParams.h"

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
     * from the curvature reached (piecewise-cubic curvature, continuous at the steps). Forward only:
     * canPropagateBackward() is false.
     *
     * Limits inside a step. OMPL checks validity at the end of each propagation step only, so the
     * propagator checks the whole step's curve: when max |dkappa/ds| over [0, d] exceeds the vehicle's
     * max_curvature_rate or max |kappa| exceeds max_curvature (exact maxima of the polynomials, relative
     * tolerance 1e-6 as CurveMotionValidator), the step is not drivable and the result is the invalid
     * state (below). Curvature is never clamped (that would drive another curve than the control says).
     *
     * Control bounds. Since dkappa/ds = a + 2 b s + 3 c s^2, a step of length h with |a| <= A,
     * |b| <= B, |c| <= C has |dkappa/ds| <= A + 2 B h + 3 C h^2 (reached when the three terms share a
     * sign at s = h), so bounds with A + 2 B h + 3 C h^2 <= max_curvature_rate, h the propagation step
     * size (OMPL passes it as \e duration), never violate the rate limit; rateLimitedControlBounds()
     * gives such bounds. No control bounds keep |kappa| <= kmax: a control held for n steps moves kappa
     * by up to n (A h + B h^2 + C h^3), so the curvature limit is enforced by the check above and by
     * FootprintValidityChecker at the step ends.
     *
     * The invalid state. A non-finite control value, a NaN, infinite or negative duration, a non-finite
     * start state or a step beyond the limits give a state whose x, y, yaw and kappa are all NaN:
     * FootprintValidityChecker rejects it (an application's own checker must reject NaN too), so
     * propagateWhileValid() stops there and no planner keeps it, instead of a silent copy of the start
     * (which would pass as a valid motion of length d that went nowhere). A zero duration leaves the
     * state unchanged (0 m driven).
     */
    class CurveStatePropagator : public ompl::control::StatePropagator
    {
    public:
        /** \throws std::invalid_argument unless \e si uses a CurvatureStateSpace and a 3-D real-vector control space */
        explicit CurveStatePropagator(const ompl::control::SpaceInformationPtr &si);

        void propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                       ompl::base::State *result) const override;

        bool canPropagateBackward() const override { return false; }

        /**
         * \brief Symmetric bounds of (a, b, c) that keep every propagation step of length <= \e stepSize
         * within the vehicle's curvature-rate limit r: the budget split equally,
         * |a| <= r/3, |b| <= r/(6 h), |c| <= r/(9 h^2), so |a| + 2 |b| h + 3 |c| h^2 <= r.
         * \throws std::invalid_argument for a non-positive or non-finite step size or curvature-rate limit
         */
        static ompl::base::RealVectorBounds rateLimitedControlBounds(const VehicleParams &vehicle, double stepSize);
    };
} // namespace lastmile
