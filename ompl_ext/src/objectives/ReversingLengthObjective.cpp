#include "lastmile/ompl_ext/objectives/ReversingLengthObjective.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace ob = ompl::base;

namespace lastmile
{
    ReversingLengthObjective::ReversingLengthObjective(const ob::SpaceInformationPtr &si, const ReversingCosts &costs)
        : ob::OptimizationObjective(si), space_(curvatureStateSpaceOf(si, "ReversingLengthObjective")), costs_(costs)
    {
        requireValid(costs);
        description_ = "Path length with reversing";
    }

    void ReversingLengthObjective::requireValid(const ReversingCosts &costs)
    {
        if (!std::isfinite(costs.reverseWeight) || !(costs.reverseWeight >= 1.0))
            throw std::invalid_argument("reverse weight must be a finite number >= 1, got " +
                                        std::to_string(costs.reverseWeight));
        if (!std::isfinite(costs.cuspPenalty) || !(costs.cuspPenalty >= 0.0))
            throw std::invalid_argument("cusp penalty must be a finite number >= 0, got " +
                                        std::to_string(costs.cuspPenalty));
    }

    ob::Cost ReversingLengthObjective::stateCost(const ob::State * /*s*/) const
    {
        return identityCost();
    }

    ob::Cost ReversingLengthObjective::motionCost(const ob::State *s1, const ob::State *s2) const
    {
        bool reverse = false;
        const CurveSolverResult r =
            space_->connectEitherWay(CurvatureStateSpace::toNode(s1), CurvatureStateSpace::toNode(s2), reverse);
        if (!r.converged())
            return infiniteCost();
        return ob::Cost(r.curve.length() * (reverse ? costs_.reverseWeight : 1.0));
    }

    double ReversingLengthObjective::routeCost(const std::vector<CurveSegment> &segments, const ReversingCosts &costs)
    {
        double cost = 0.0;
        for (std::size_t i = 0; i < segments.size(); ++i)
        {
            const CurveSegment &seg = segments[i];
            cost += seg.curve.length() * (seg.start.reverse ? costs.reverseWeight : 1.0);
            if (i > 0 && seg.start.reverse != segments[i - 1].start.reverse)
                cost += costs.cuspPenalty;
        }
        return cost;
    }
} // namespace lastmile
