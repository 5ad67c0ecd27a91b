#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Pose2.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/StaticObstacles.h"

namespace lastmile
{
    /**
     * \brief Static collision checking of a circle-covered footprint (the paper's three circles, or one
     * for a squat shape) against a scenario's bounds and static obstacles, with FCL.
     *
     * Obstacles are held in an FCL dynamic AABB tree: disks and points as spheres at z = 0, polygons as
     * ear-clipped triangles extruded to convex prisms over z in [-1, 1] (solid, so a circle wholly inside
     * a polygon collides), occupied grid cells merged into boxes. The footprint circles are spheres at
     * z = 0. Since every piece is a vertical extrusion containing z = 0, sphere-versus-piece tests are
     * exactly the planar circle-versus-shape tests.
     *
     * The bounds are handled analytically with the exact rectangle: a pose is in bounds when the
     * rectangle lies inside the closed bounds box (touching an edge is inside), as the scenario format
     * requires of the start and the goal. The circles, which stick out of the rectangle, are only
     * checked against the obstacles.
     *
     * All queries are const and safe to call concurrently from several threads (each query builds its
     * own FCL query object; the tree is only read).
     */
    class CollisionWorld
    {
    public:
        /** \brief Default margin of motion checks, m: the inflation every sample must pass (see isMotionValid()). */
        static constexpr double DEFAULT_MOTION_MARGIN = 0.01;

        /**
         * \brief Build the world. Throws std::invalid_argument naming the offending obstacle (by index)
         * and the reason for empty or non-finite bounds, negative or non-finite sizes, polygons that are
         * not simple or have fewer than three distinct non-collinear vertices, and grids whose cell
         * vector does not match their size.
         */
        CollisionWorld(const Bounds &bounds, const std::vector<StaticObstacle> &obstacles,
                       const CircleFootprint &footprint);

        /** \brief The world of a scenario: its bounds, static obstacles and the vehicle's footprint. */
        explicit CollisionWorld(const Scenario &scenario);

        ~CollisionWorld();
        CollisionWorld(CollisionWorld &&other) noexcept;
        CollisionWorld &operator=(CollisionWorld &&other) noexcept;
        CollisionWorld(const CollisionWorld &) = delete;
        CollisionWorld &operator=(const CollisionWorld &) = delete;

        const CircleFootprint &footprint() const { return footprint_; }
        const Bounds &bounds() const { return bounds_; }

        /** \brief Number of FCL pieces (spheres, triangle prisms, boxes) the obstacles became. */
        std::size_t pieceCount() const;

        /**
         * \brief True when the exact rectangle is inside the bounds and no circle overlaps an obstacle.
         * False for non-finite poses.
         */
        bool isValid(const Pose2 &pose) const;

        /**
         * \brief isValid() with every circle's radius grown by \e inflation and the rectangle kept at least
         * \e inflation inside the bounds (m, finite, >= 0; otherwise std::invalid_argument).
         */
        bool isValid(const Pose2 &pose, double inflation) const;

        /**
         * \brief Signed clearance of the footprint at \e pose, m: the smallest distance from a circle to an
         * obstacle, or from the exact rectangle to the bounds' edges.
         *
         * Exact (to about 1e-9 m) when positive; > 0 implies isValid() and an invalid pose gives <= 0:
         * minus the largest protrusion when the rectangle sticks out of the bounds, else 0 when a circle
         * overlaps an obstacle. No depth into obstacles is given: FCL 0.7's penetration depth for convex
         * pieces is not robust (its EPA can fail an assertion), and the depth into one piece (a triangle,
         * a box) is not the depth into their union. Throws std::invalid_argument for a non-finite pose.
         */
        double clearance(const Pose2 &pose) const;

        /** \brief True when \e circle touches no obstacle (bounds are not considered). */
        bool isCircleFree(const Circle &circle) const;

        /**
         * \brief Distance from \e circle to the nearest static obstacle, m (bounds not considered), e.g.
         * for a pedestrian. Exact when positive; 0 when they overlap; infinity when there are no obstacles.
         */
        double obstacleDistance(const Circle &circle) const;

        /**
         * \brief Signed distance from the exact rectangle at \e pose to the nearest bounds edge, m: negative
         * when it sticks out (by that much), 0 when it touches an edge.
         */
        double boundsDistance(const Pose2 &pose) const;

        /**
         * \brief Largest arc-length spacing of pose samples such that, along any curve with |kappa| <=
         * \e maxCurvature, samples valid with inflation \e margin prove every pose between them valid
         * without inflation: 2 margin / sqrt(1 + (d_max maxCurvature)^2), d_max the largest circle offset.
         *
         * A circle centre at offset d moves at speed |u + d kappa n| = sqrt(1 + d^2 kappa^2) per unit arc
         * length (u, n the unit heading and normal), so every intermediate centre is within half a
         * spacing times that speed of a sample's centre, and its circle lies inside that sample's
         * inflated circle. Throws std::invalid_argument unless margin > 0 and maxCurvature >= 0, finite.
         * (The rectangle's corners move faster, up to cornerSpeedBound(); isMotionValid() keeps it
         * correspondingly farther inside the bounds.)
         */
        double motionCheckSpacing(double margin, double maxCurvature) const;

        /**
         * \brief Check a motion given by its poses \e poseAt(s), s in [0, \e length] the arc length of the
         * reference point, with |kappa| <= \e maxCurvature.
         *
         * A sample whose circles are free with inflation r (its rectangle r cornerSpeedBound() /
         * centreSpeedBound() inside the bounds) proves every pose within r / centreSpeedBound() of arc
         * length on either side valid. Samples: both ends, then the midpoint of every interval whose end
         * samples' covers do not meet, breadth first (a colliding motion is rejected early). Each sample
         * is tried at inflation 0.5 m, else at \e margin (failing that, the motion is rejected), then
         * 0.1 m; its cover is the largest it passed. True therefore proves every pose of the motion valid
         * (no missed collisions); every motion whose circles stay more than \e margin from the obstacles
         * (and the rectangle correspondingly inside the bounds) is accepted; one passing closer may be
         * rejected. At most twice the samples of the uniform spacing motionCheckSpacing(margin,
         * maxCurvature), far fewer in open space. Throws std::invalid_argument for a negative or
         * non-finite length, and when consecutive samples of an accepted motion move farther than their
         * arc-length distance or turn more than maxCurvature allows (the curve breaks the precondition
         * that makes the check exact).
         */
        bool isMotionValid(const std::function<Pose2(double)> &poseAt, double length, double maxCurvature,
                           double margin = DEFAULT_MOTION_MARGIN) const;

        /**
         * \brief Largest speed of a point of the exact rectangle per unit arc length of the reference point
         * on a curve with |kappa| <= \e maxCurvature: sqrt((1 + w kmax / 2)^2 + (l kmax / 2)^2), a corner's.
         */
        double cornerSpeedBound(double maxCurvature) const;

        /**
         * \brief Largest speed of a circle centre per unit arc length of the reference point on a curve with
         * |kappa| <= \e maxCurvature: sqrt(1 + (d_max maxCurvature)^2), d_max the largest circle offset.
         */
        double centreSpeedBound(double maxCurvature) const;

    private:
        struct Impl;

        /** boundsDistance() of the rectangle centred at \e centre with unit heading \e axis. */
        double boundsDistance(const Eigen::Vector2d &centre, const Eigen::Vector2d &axis) const;
        /** Circles of \e radius free of obstacles, rectangle at least \e boundsInflation inside the bounds. */
        bool poseValid(const Pose2 &pose, double radius, double boundsInflation) const;
        /** The footprint's circles, of \e radius, centred on \e centre's line \e axis, free of obstacles. */
        bool circlesFree(const Eigen::Vector2d &centre, const Eigen::Vector2d &axis, double radius) const;

        CircleFootprint footprint_;
        Bounds bounds_;
        std::unique_ptr<Impl> impl_;
    };
} // namespace lastmile
