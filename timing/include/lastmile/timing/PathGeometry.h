#pragma once

#include <functional>
#include <string>

#include "lastmile/core/PathNode.h"

namespace lastmile::timing
{
    /**
     * \brief The path's geometry between nodes: the pose, curvature and arc length at arc length s
     * (s from the first node's s to the last node's). The planner passes its exact curves.
     */
    using PathGeometry = std::function<PathNode(double s)>;

    /**
     * \brief The default geometry: position linear between nodes, heading turning linearly the short
     * way, curvature linear. \e path must outlive the returned function's use... so it is copied.
     */
    PathGeometry linearPathGeometry(const GeometricPath &path);

    /**
     * \brief Whether node \e k of \e path is a cusp: an inner node where the direction of travel
     * (PathNode::reverse) differs from the previous node's (the last node's flag is unused).
     */
    inline bool isCusp(const GeometricPath &path, std::size_t k)
    {
        return k > 0 && k + 1 < path.size() && path[k].reverse != path[k - 1].reverse;
    }

    /**
     * \brief Checks a path for the timing layer: at least two nodes, finite values, strictly
     * increasing s (no zero-length segments). Returns an empty string when fine, else the reason
     * naming the first offending node.
     */
    std::string validatePath(const GeometricPath &path);
} // namespace lastmile::timing
