#include "lastmile/ompl_ext/objectives/ClearanceObjective.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        bool positiveFinite(double v)
        {
            return std::isfinite(v) && v > 0.0;
        }
    } // namespace

    ClearanceObjective::ClearanceObjective(const ob::SpaceInformationPtr &si,
                                           std::shared_ptr<const CollisionWorld> world, double margin, double spacing)
        : ob::OptimizationObjective(si),
          space_(si ? dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()) : nullptr),
          world_(std::move(world)), margin_(margin), spacing_(spacing)
    {
        if (!space_)
            throw std::invalid_argument("ClearanceObjective: needs a lastmile::CurvatureStateSpace");
        if (!world_)
            throw std::invalid_argument("ClearanceObjective: needs a CollisionWorld");
        if (!positiveFinite(margin_) || !positiveFinite(spacing_))
            throw std::invalid_argument("ClearanceObjective: margin and spacing must be positive finite numbers");
        description_ = "Clearance";
    }

    ob::Cost ClearanceObjective::stateCost(const ob::State * /*s*/) const
    {
        return identityCost();
    }

    ob::Cost ClearanceObjective::motionCost(const ob::State *s1, const ob::State *s2) const
    {
        const CurveSolverResult r = space_->connect(s1, s2);
        return r.converged() ? ob::Cost(curveCost(CurvatureStateSpace::toNode(s1), r.curve)) : infiniteCost();
    }

    double ClearanceObjective::penalty(double clearance) const
    {
        const double shortfall = std::max(0.0, 1.0 - clearance / margin_);
        return shortfall * shortfall;
    }

    double ClearanceObjective::curveCost(const PathNode &start, const CubicCurvatureCurve &curve) const
    {
        const CurveSegment segment{start, curve};
        const double length = curve.length();
        const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing_)));
        const double ds = length / pieces;
        double sum = 0.0;
        for (int i = 0; i < pieces; ++i)
            sum += penalty(world_->clearance(segment.at((i + 0.5) * ds).pose));
        return sum * ds;
    }
} // namespace lastmile
