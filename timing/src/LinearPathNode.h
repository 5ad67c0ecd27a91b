#pragma once

// Internal: the default (linear) geometry as a plain function, for the library's own loops over a path
// (linearPathGeometry() wraps it in a PathGeometry, which copies the path and calls through
// std::function on every pose).

#include <cstddef>

#include "lastmile/core/PathNode.h"

namespace lastmile::timing::detail
{
    /**
     * The node of linearPathGeometry(path) at arc length \e s (the same arithmetic). \e segment: where \e s
     * probably lies (segment i joins nodes i and i + 1); used when s is inside it, which saves the binary
     * search and finds the same nodes.
     */
    PathNode linearPathNode(const GeometricPath &path, double s, std::size_t segment = 0);
} // namespace lastmile::timing::detail
