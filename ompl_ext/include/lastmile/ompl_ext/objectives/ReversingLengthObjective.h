#pragma once

#include <vector>

#include <ompl/base/OptimizationObjective.h>

#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /** \brief What reversing costs in metres of forward driving (ReversingLengthObjective, CurveBiRRT). */
    struct ReversingCosts
    {
        /** A reversed metre costs this many metres (>= 1). */
        double reverseWeight{2.0};
        /** Each cusp (a stop to change direction) costs this many metres (>= 0). */
        double cuspPenalty{5.0};
    };

    /**
     * \brief Path length with reversing penalised: a forward metre costs 1, a reversed metre
     * ReversingCosts::reverseWeight, and a route's every cusp ReversingCosts::cuspPenalty more.
     *
     * routeCost() scores a route of CurveSegments (what CurveBiRRT compares its routes by). As an OMPL
     * objective on states, motionCost() is the joining curve's length (CurvatureStateSpace::connectEitherWay(),
     * weighted when it is driven backwards); a cusp involves three states, so OMPL's sum of motion costs leaves
     * the cusp penalty out. With no reversing, the cost is exactly the path length.
     */
    class ReversingLengthObjective : public ompl::base::OptimizationObjective
    {
    public:
        /** \throws std::invalid_argument when \e si's space is not a CurvatureStateSpace or a cost is out of range */
        ReversingLengthObjective(const ompl::base::SpaceInformationPtr &si, const ReversingCosts &costs = {});

        const ReversingCosts &costs() const { return costs_; }

        /** \brief The identity cost: only motions cost. */
        ompl::base::Cost stateCost(const ompl::base::State *s) const override;
        /** \brief The weighted length of the curve joining \e s1 to \e s2; infinity when there is none. */
        ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;

        /** \brief Forward length + weight x reversed length + penalty x cusps of \e segments, m. */
        static double routeCost(const std::vector<CurveSegment> &segments, const ReversingCosts &costs);

        /** \throws std::invalid_argument unless weight >= 1 and penalty >= 0, both finite */
        static void requireValid(const ReversingCosts &costs);

    private:
        const CurvatureStateSpace *space_;
        ReversingCosts costs_;
    };
} // namespace lastmile
