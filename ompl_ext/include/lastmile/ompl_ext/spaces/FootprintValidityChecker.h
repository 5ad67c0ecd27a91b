#pragma once

#include <memory>

#include <ompl/base/StateValidityChecker.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile
{
    /**
     * \brief State validity for a CurvatureStateSpace: |kappa| <= the vehicle's max curvature and the
     * footprint circles inside the bounds and clear of every static obstacle of a CollisionWorld.
     * clearance() is the world's signed footprint clearance. Thread safe (the world's queries are const).
     */
    class FootprintValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        /**
         * \brief \e si must use a CurvatureStateSpace (its vehicle gives the curvature limit).
         * \throws std::invalid_argument for a null world or another state space
         */
        FootprintValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                 std::shared_ptr<const CollisionWorld> world);

        bool isValid(const ompl::base::State *state) const override;
        /** \brief isValid() and the clearance (m) in \e dist. */
        bool isValid(const ompl::base::State *state, double &dist) const override;
        double clearance(const ompl::base::State *state) const override;

        const CollisionWorld &world() const { return *world_; }
        const std::shared_ptr<const CollisionWorld> &worldPtr() const { return world_; }

    private:
        std::shared_ptr<const CollisionWorld> world_;
        double maxCurvature_;
    };
} // namespace lastmile
