#pragma once

#include <Eigen/Core>

#include "lastmile/core/Scenario.h"

namespace lastmile::test
{
    /** \brief Add a static disk at (x, y) of radius r to \e sc (test worlds built by hand). */
    inline void addDisk(Scenario &sc, double x, double y, double r)
    {
        sc.staticObstacles.emplace_back(DiskObstacle{Eigen::Vector2d(x, y), r});
    }
} // namespace lastmile::test
