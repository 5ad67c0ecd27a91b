#include "lastmile/ompl_ext/objectives/CurvatureRateObjective.h"

#include <cmath>
#include <stdexcept>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace ob = ompl::base;

namespace lastmile
{
    CurvatureRateObjective::CurvatureRateObjective(const ob::SpaceInformationPtr &si)
        : ob::OptimizationObjective(si), space_(curvatureStateSpaceOf(si, "CurvatureRateObjective"))
    {
        description_ = "Curvature rate";
    }

    ob::Cost CurvatureRateObjective::stateCost(const ob::State * /*s*/) const
    {
        return identityCost();
    }

    ob::Cost CurvatureRateObjective::motionCost(const ob::State *s1, const ob::State *s2) const
    {
        bool reverse = false; // the same curvature profile either way, read from the other end
        const CurveSolverResult r =
            space_->connectEitherWay(CurvatureStateSpace::toNode(s1), CurvatureStateSpace::toNode(s2), reverse);
        return r.converged() ? ob::Cost(curveCost(r.curve)) : infiniteCost();
    }

    double CurvatureRateObjective::curveCost(const CubicCurvatureCurve &curve)
    {
        // dkappa/ds = a + 2 b s + 3 c s^2; its square integrated term by term over [0, L].
        const double a = curve.a(), b = curve.b(), c = curve.c(), L = curve.length();
        const double L2 = L * L, L3 = L2 * L;
        return a * a * L + 2.0 * a * b * L2 + (4.0 * b * b + 6.0 * a * c) * L3 / 3.0 + 3.0 * b * c * L3 * L +
               9.0 * c * c * L3 * L2 / 5.0;
    }
} // namespace lastmile
