#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"

namespace lastmile::viz
{
    /**
     * \brief The picture of a planning run, as the paper's Fig. 6(a): static obstacles, both trees
     * (their curves: start tree blue, goal tree green), the samples (red dots; mixture samples
     * orange), the start and goal footprints, the planner's first path (faded purple, dashed) and
     * the solution path (black) with the car's
     * rectangle drawn every \e footprintSpacing metres along it.
     */
    std::string renderPlanSvg(const Scenario &scenario, const CurveBiRRT &planner,
                              const std::vector<CurveSegment> &solution, double footprintSpacing = 2.0);
} // namespace lastmile::viz
