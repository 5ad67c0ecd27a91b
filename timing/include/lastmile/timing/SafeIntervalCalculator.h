#pragma once

#include <vector>

#include "lastmile/core/Footprint.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/PathGeometry.h"
#include "lastmile/timing/TimeInterval.h"

namespace lastmile::timing
{
    /** \brief Settings of the safe-interval computation. */
    struct SafeIntervalOptions
    {
        double horizonStart{0.0}; ///< s
        double horizonEnd{60.0};  ///< s
        /** Largest extra radius of a segment's covering circles over the swept car circles, m. */
        double sweepInflation{0.1};
        /** |dtheta/ds| bound of a caller-supplied geometry, 1/m (the default geometry computes its own). */
        double curvatureBound{0.25};
        /** Collision-time resolution of the bisection for rotating or uncertain obstacles, s. */
        double bisectionTolerance{1e-3};
        /** Obstacle motion pieces are split so that the heading turns at most this much, rad. */
        double maxHeadingStep{0.2};
    };

    /**
     * \brief Collision and safe intervals of static sets of circles against predicted obstacles.
     *
     * A circle (q, R) and an obstacle circle moving linearly collide while |c(t) - q| <= R + r: a
     * quadratic inequality in t, solved in closed form. A box obstacle is replaced by its covering
     * circles (CircleFootprint), a conservative cover of the exact box. When the obstacle turns on
     * a piece, its offset circles leave the straight line by at most a sagitta-type bound, added to
     * the radius; when the radius grows with time (prediction uncertainty), each window is tested
     * with the largest radius (over-approximation) and the smallest (under-approximation) and
     * bisected until both agree within bisectionTolerance; the over-approximation is kept, so a
     * collision time is never missed.
     *
     * Node safe intervals use the car's circles at the node pose. Segment safe intervals use
     * circles that cover the car's circles at every pose of the segment (see segmentCover()): if
     * [t_i, t_{i+1}] lies inside one safe interval of segment i, the car is collision-free for any
     * motion along segment i during that time.
     */
    class SafeIntervalCalculator
    {
    public:
        SafeIntervalCalculator(const CircleFootprint &car, const SafeIntervalOptions &options);

        const SafeIntervalOptions &options() const { return options_; }

        /** \brief The union of times within the horizon at which any probe circle meets the obstacle. */
        IntervalList collisionIntervals(const std::vector<Circle> &probe, const ObstaclePrediction &obstacle) const;

        /** \brief The horizon minus every obstacle's collision intervals. */
        IntervalList safeIntervals(const std::vector<Circle> &probe, const ObstacleList &obstacles) const;

        /**
         * \brief Circles covering the car's circles at every pose of geometry(s), s in [sa, sb], given
         * |dp/ds| <= positionRate and |dtheta/ds| <= headingRate along it: the segment is cut into pieces
         * short enough that each circle's centre stays within sweepInflation of the piece-midpoint centre.
         */
        std::vector<Circle> segmentCover(const PathGeometry &geometry, double sa, double sb, double positionRate,
                                         double headingRate) const;

        /** \brief Safe intervals of every node pose. */
        std::vector<IntervalList> nodeSafeIntervals(const GeometricPath &path, const ObstacleList &obstacles) const;

        /**
         * \brief Safe intervals of every segment's swept region (n - 1 lists). With an empty \e geometry
         * the nodes are joined linearly and the exact rates of that interpolation are used; otherwise
         * the geometry is assumed arc-length parametrised with |kappa| <= curvatureBound.
         */
        std::vector<IntervalList> segmentSafeIntervals(const GeometricPath &path, const PathGeometry &geometry,
                                                       const ObstacleList &obstacles) const;

    private:
        /** An obstacle's motion pieces and covering circles, computed once per path. */
        struct PreparedObstacle
        {
            const ObstaclePrediction *obstacle{nullptr};
            std::vector<MotionSegment> pieces;
            std::vector<double> reach; ///< per piece: radius about the pose centre covering every circle
            std::vector<double> offsets;
            double radius{0.0};
        };

        PreparedObstacle prepare(const ObstaclePrediction &obstacle) const;

        /** Smallest-ish circle containing every probe circle (centroid + farthest reach). */
        static Circle boundingCircle(const std::vector<Circle> &probe);

        /** Appends the collision intervals of \e probe (bounded by \e probeBound) with one obstacle. */
        void collide(const std::vector<Circle> &probe, const Circle &probeBound, const PreparedObstacle &prepared,
                     IntervalList &hits) const;

        /** \e hits: a scratch buffer (reused across calls). */
        IntervalList safeIntervals(const std::vector<Circle> &probe, const std::vector<PreparedObstacle> &prepared,
                                   IntervalList &hits) const;

        /** segmentCover() into \e cover (cleared first) for any callable geometry (the linear one directly). */
        template <typename Geometry>
        void segmentCover(const Geometry &geometry, double sa, double sb, double positionRate, double headingRate,
                          std::vector<Circle> &cover) const;

        void collidePiece(const std::vector<Circle> &probe, const ObstaclePrediction &obstacle,
                          const MotionSegment &piece, const std::vector<double> &offsets, double radius,
                          IntervalList &out) const;

        CircleFootprint car_;
        SafeIntervalOptions options_;
    };
} // namespace lastmile::timing
