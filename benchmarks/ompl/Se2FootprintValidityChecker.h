#pragma once

#include <memory>
#include <utility>

#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile::bench
{
    /**
     * \brief State validity for OMPL's SE(2)-based spaces (Dubins, Reeds-Shepp) with exactly the check
     * lastmile's FootprintValidityChecker makes: the three footprint circles against a CollisionWorld.
     * The world is shared, so a benchmark can swap its contents between runs.
     */
    class Se2FootprintValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        Se2FootprintValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                    std::shared_ptr<const CollisionWorld> world)
            : ompl::base::StateValidityChecker(si), world_(std::move(world))
        {
            specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
        }

        bool isValid(const ompl::base::State *state) const override { return world_->isValid(pose(state)); }

        double clearance(const ompl::base::State *state) const override { return world_->clearance(pose(state)); }

    private:
        static Pose2 pose(const ompl::base::State *state)
        {
            const auto *s = state->as<ompl::base::SE2StateSpace::StateType>();
            return {s->getX(), s->getY(), s->getYaw()};
        }

        std::shared_ptr<const CollisionWorld> world_;
    };
} // namespace lastmile::bench
