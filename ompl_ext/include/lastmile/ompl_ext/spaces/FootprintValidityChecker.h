#pragma once

#include <memory>

#include <ompl/base/StateValidityChecker.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile
{
    /**
     * \brief State validity for a CurvatureStateSpace: |kappa| <= the vehicle's max curvature and the
     * footprint circles inside the bounds and clear of every static obstacle of a CollisionWorld.
     * clearance() is the world's signed footprint clearance, and <= 0 for every invalid state (as OMPL
     * reads it: no distance to the nearest invalid state). Thread safe (the world's queries are const).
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
        /** \brief isValid() and clearance() (m) in \e dist: \e dist <= 0 whenever false is returned. */
        bool isValid(const ompl::base::State *state, double &dist) const override;
        /**
         * \brief The world's signed clearance of the footprint (m): > 0 only for a valid state. A curvature
         * that is NaN or beyond the limit gives min(footprint clearance, 0), so 0 for a free pose; a
         * colliding or out-of-bounds footprint gives the world's value (<= 0); a non-finite pose -inf.
         */
        double clearance(const ompl::base::State *state) const override;

        const CollisionWorld &world() const { return *world_; }
        const std::shared_ptr<const CollisionWorld> &worldPtr() const { return world_; }

    private:
        /** \brief |kappa| within the vehicle's limit (relative tolerance 1e-9); false for NaN. */
        bool curvatureValid(double kappa) const;

        std::shared_ptr<const CollisionWorld> world_;
        double maxCurvature_;
    };
} // namespace lastmile
