#pragma once

#include <memory>

#include <ompl/base/StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile::bench
{
    /**
     * \brief An OMPL car setup on \e space (a DubinsStateSpace or ReedsSheppStateSpace, whose bounds are
     * set to the scenario's) for \e sc: Se2FootprintValidityChecker over \e world (shared, so a
     * benchmark can swap its contents), motions checked at states \e spacing m apart along the curve,
     * the start pose and Se2PoseGoal with the scenario's tolerances. With \e refineForWholeTime the
     * objective is path length with a cost threshold no path meets, so optimising planners refine until
     * their termination condition.
     */
    std::shared_ptr<ompl::geometric::SimpleSetup> makeSe2Setup(const Scenario &sc,
                                                               const std::shared_ptr<ompl::base::StateSpace> &space,
                                                               const std::shared_ptr<const CollisionWorld> &world,
                                                               double spacing, bool refineForWholeTime);
} // namespace lastmile::bench
