#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile
{
    /** \brief Weights of the "smooth" objective (see makeObjective()). */
    struct SmoothObjectiveWeights
    {
        /** Per metre of path length (the reference term). */
        double length{1.0};
        /** Per 1/m^3 of integrated (dkappa/ds)^2, in metres of length: a route with a clothoid of
            sharpness 0.05 1/m^2 over 10 m (0.025 1/m^3) pays 5 m. */
        double curvatureRate{200.0};
        /** Per metre of ClearanceObjective's penalised length: a metre driven touching an obstacle
            costs two metres of detour. */
        double clearance{2.0};
        /** ClearanceObjective's margin, m. */
        double clearanceMargin{1.0};
    };

    /** \brief The names makeObjective() knows, the default first: "length", "smooth". */
    const std::vector<std::string> &objectiveNames();

    /** \brief True when \e name is one of objectiveNames(). */
    bool isObjectiveName(const std::string &name);

    /** \brief objectiveNames() joined with ", " (for messages). */
    std::string objectiveNameList();

    /**
     * \brief The optimisation objective called \e name on \e si:
     * - "length" (the default): OMPL's PathLengthOptimizationObjective (the arc length of the curves);
     * - "smooth": a MultiOptimizationObjective of path length, CurvatureRateObjective and
     *   ClearanceObjective with \e weights (SmoothObjectiveWeights documents the defaults). The
     *   clearance is measured in \e world, or when it is null in the world of \e si's
     *   FootprintValidityChecker.
     * \throws std::invalid_argument for an unknown name (naming it and the known names), or for
     *         "smooth" without a world
     */
    ompl::base::OptimizationObjectivePtr
    makeObjective(const std::string &name, const ompl::base::SpaceInformationPtr &si,
                  std::shared_ptr<const CollisionWorld> world = nullptr,
                  const SmoothObjectiveWeights &weights = SmoothObjectiveWeights());
} // namespace lastmile
