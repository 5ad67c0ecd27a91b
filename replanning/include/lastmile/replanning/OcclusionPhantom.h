#pragma once

#include <optional>
#include <vector>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/StaticObstacles.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::replanning
{
    /** \brief The vehicle assumed to come out of the unseen part of the path (OcclusionPhantom.h). */
    struct PhantomParams
    {
        double speed{3.0};  ///< m/s, the traffic speed of the low-speed scenarios
        double length{4.5}; ///< m, a car
        double width{1.9};  ///< m
        /** It keeps to its right of the ego's path by up to this, where the static obstacles leave room, m. */
        double maxShift{3.5};
        /** Clearance it keeps from static obstacles when shifted, m. */
        double margin{0.2};
        /** Path sampling step of the visibility test and of its waypoints, m. */
        double step{2.0};
    };

    /**
     * \brief True when the straight line of sight from \e sensor to \e target crosses one of the disks
     * or polygons of \e occluders (grids and point sets do not block the view).
     */
    bool lineOfSightBlocked(const std::vector<StaticObstacle> &occluders, const Eigen::Vector2d &sensor,
                            const Eigen::Vector2d &target);

    /**
     * \brief A conservative stand-in for what the sensor cannot see: a car at the first point of the
     * remaining path whose centre is hidden from the sensor by \e scenario's static obstacles
     * (lineOfSightBlocked()), driving the
     * path backwards towards the ego at \e params.speed and keeping to its right as far as the static
     * obstacles allow (so it passes a waiting ego where there is room, and meets it head-on where
     * there is none, e.g. in a narrow passage). It stands at the ego's current place at the end.
     *
     * Empty when every sampled point of the remaining path is visible. \e t is the current time.
     */
    std::optional<MovingObstacle> occlusionPhantom(const std::vector<CurveSegment> &path, double fromS, double t,
                                                   const Eigen::Vector2d &sensor, const Scenario &scenario,
                                                   const PhantomParams &params);
} // namespace lastmile::replanning
