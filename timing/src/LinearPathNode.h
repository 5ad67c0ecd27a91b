#pragma once

// Internal: the default (linear) geometry as a plain function, for the library's own loops over a path
// (linearPathGeometry() wraps it in a PathGeometry, which copies the path and calls through
// std::function on every pose).

#include "lastmile/core/PathNode.h"

namespace lastmile::timing::detail
{
    /** The node of linearPathGeometry(path) at arc length \e s (the same arithmetic). */
    PathNode linearPathNode(const GeometricPath &path, double s);
} // namespace lastmile::timing::detail
