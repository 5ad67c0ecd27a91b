#pragma once

#include <ompl/base/OptimizationObjective.h>

#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /**
     * \brief Smoothness as an OMPL objective: the motion cost between two states of a
     * CurvatureStateSpace is the integral of (dkappa/ds)^2 along the cubic-curvature curve that joins
     * them (the boundary-value problem the space and the motion validator solve), in 1/m^3; the state
     * cost is the identity. A straight line and a circular arc cost 0; a clothoid of sharpness c and
     * length L costs c^2 L. A pair the solver cannot join (never an edge of a valid path) costs infinity.
     *
     * The integral of the squared quadratic dkappa/ds = a + 2 b s + 3 c s^2 is evaluated in closed form.
     */
    class CurvatureRateObjective : public ompl::base::OptimizationObjective
    {
    public:
        /** \throws std::invalid_argument when \e si's space is not a CurvatureStateSpace */
        explicit CurvatureRateObjective(const ompl::base::SpaceInformationPtr &si);

        /** \brief The identity cost: only motions cost. */
        ompl::base::Cost stateCost(const ompl::base::State *s) const override;
        /** \brief curveCost() of the curve joining \e s1 to \e s2; infinity when there is none. */
        ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;

        /** \brief The integral of (dkappa/ds)^2 over \e curve, 1/m^3 (closed form). */
        static double curveCost(const CubicCurvatureCurve &curve);

    private:
        const CurvatureStateSpace *space_;
    };
} // namespace lastmile
