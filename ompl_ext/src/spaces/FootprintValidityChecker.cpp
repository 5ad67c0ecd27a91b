#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace lastmile
{
    namespace
    {
        double maxCurvatureOf(const ompl::base::SpaceInformationPtr &si)
        {
            const auto *space = si ? dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()) : nullptr;
            if (!space)
                throw std::invalid_argument("FootprintValidityChecker: the space information must use a "
                                            "CurvatureStateSpace");
            return space->vehicle().maxCurvature;
        }
    } // namespace

    FootprintValidityChecker::FootprintValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                                       std::shared_ptr<const CollisionWorld> world)
        : ompl::base::StateValidityChecker(si), world_(std::move(world)), maxCurvature_(maxCurvatureOf(si))
    {
        if (!world_)
            throw std::invalid_argument("FootprintValidityChecker: null collision world");
        specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
    }

    bool FootprintValidityChecker::curvatureValid(double kappa) const
    {
        // A relative tolerance: curvature levels and solver results land on the limit up to rounding.
        return std::abs(kappa) <= maxCurvature_ * (1.0 + 1e-9); // false for NaN
    }

    bool FootprintValidityChecker::isValid(const ompl::base::State *state) const
    {
        const auto *s = state->as<CurvatureStateSpace::StateType>();
        if (!curvatureValid(s->getKappa()))
            return false;
        return world_->isValid(s->pose());
    }

    bool FootprintValidityChecker::isValid(const ompl::base::State *state, double &dist) const
    {
        dist = clearance(state);
        return isValid(state);
    }

    double FootprintValidityChecker::clearance(const ompl::base::State *state) const
    {
        const auto *s = state->as<CurvatureStateSpace::StateType>();
        const Pose2 pose = s->pose();
        if (!isFinite(pose))
            return -std::numeric_limits<double>::infinity();
        const double c = world_->clearance(pose);
        // An invalid curvature makes the state invalid wherever the footprint is: nothing to clear.
        return curvatureValid(s->getKappa()) ? c : std::min(c, 0.0);
    }
} // namespace lastmile
