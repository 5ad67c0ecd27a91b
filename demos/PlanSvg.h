#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/PathNode.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"

namespace lastmile::viz
{
    /**
     * \brief The picture of a planning run, as the paper's Fig. 6(a): static obstacles, both trees
     * (their curves: start tree blue, goal tree green), the samples (red dots; mixture samples
     * orange), the start and goal footprints, the planner's first path (faded purple, dashed) and
     * the solution path with the car's rectangle drawn every \e footprintSpacing metres along it:
     * driven forward black, in reverse dashed orange (class 'reverse'), each cusp circled (class
     * 'cusp'). Reversed tree edges are dashed.
     */
    std::string renderPlanSvg(const Scenario &scenario, const CurveBiRRT &planner,
                              const std::vector<CurveSegment> &solution, double footprintSpacing = 2.0);

    /** \brief A stretch of a path driven in one direction. */
    struct DirectionStretch
    {
        bool reverse{false};
        std::vector<Eigen::Vector2d> points;
    };

    /**
     * \brief \e path's positions cut at its cusps (interior nodes whose PathNode::reverse differs from
     * the previous node's): each stretch runs from the start or a cusp to the next cusp or the end,
     * the cusp belonging to both. Empty for an empty path.
     */
    std::vector<DirectionStretch> directionStretches(const GeometricPath &path);
} // namespace lastmile::viz
