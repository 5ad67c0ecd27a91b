#pragma once

#include <memory>

#include <ompl/base/OptimizationObjective.h>

#include "lastmile/core/PathNode.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /**
     * \brief Keeping away from obstacles as an OMPL objective: along the cubic-curvature curve between
     * two states of a CurvatureStateSpace, the integral over arc length of (1 - c(s) / margin)^2 where
     * the footprint's clearance c(s) (CollisionWorld::clearance(): to the static obstacles and the
     * bounds) is below the margin, and of 0 elsewhere. The cost is in metres of "penalised length": a
     * motion that stays at least \e margin from everything costs 0, one that touches an obstacle over
     * its whole length costs its length. The state cost is the identity; a pair the solver cannot join
     * costs infinity.
     *
     * The integral is the midpoint rule over pieces at most \e spacing long (one clearance query each).
     */
    class ClearanceObjective : public ompl::base::OptimizationObjective
    {
    public:
        /** \brief Default margin below which clearance is penalised, m. */
        static constexpr double DEFAULT_MARGIN = 1.0;
        /** \brief Default length of the integration pieces, m. */
        static constexpr double DEFAULT_SPACING = 0.25;

        /**
         * \throws std::invalid_argument when \e si's space is not a CurvatureStateSpace, \e world is null,
         *         or \e margin or \e spacing is not a positive finite number
         */
        ClearanceObjective(const ompl::base::SpaceInformationPtr &si, std::shared_ptr<const CollisionWorld> world,
                           double margin = DEFAULT_MARGIN, double spacing = DEFAULT_SPACING);

        /** \brief The identity cost: only motions cost. */
        ompl::base::Cost stateCost(const ompl::base::State *s) const override;
        /** \brief curveCost() of the curve joining \e s1 to \e s2; infinity when there is none. */
        ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;

        /** \brief The penalty integral of \e curve driven from \e start, m. */
        double curveCost(const PathNode &start, const CubicCurvatureCurve &curve) const;
        /** \brief The integrand at clearance \e clearance: (1 - clearance / margin)^2 below the margin, else 0. */
        double penalty(double clearance) const;

        double margin() const { return margin_; }

    private:
        const CurvatureStateSpace *space_;
        std::shared_ptr<const CollisionWorld> world_;
        double margin_;
        double spacing_;
    };
} // namespace lastmile
