#pragma once

// Exact planar geometry used as the tests' independent oracle (no FCL, no triangulation).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/StaticObstacles.h"

namespace lastmile::test
{
    inline double cross2(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
    {
        return a.x() * b.y() - a.y() * b.x();
    }

    inline double pointSegmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
    {
        const Eigen::Vector2d ab = b - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        return (a + t * ab - p).norm();
    }

    /** Crossing-number point-in-polygon (either orientation). */
    inline bool pointInPolygon(const Eigen::Vector2d &p, const std::vector<Eigen::Vector2d> &poly)
    {
        bool inside = false;
        for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        {
            const Eigen::Vector2d &a = poly[i], &b = poly[j];
            if ((a.y() > p.y()) != (b.y() > p.y()) &&
                p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
                inside = !inside;
        }
        return inside;
    }

    /** Signed distance from p to the polygon region: negative inside. */
    inline double pointPolygonSignedDistance(const Eigen::Vector2d &p, const std::vector<Eigen::Vector2d> &poly)
    {
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < poly.size(); ++i)
            d = std::min(d, pointSegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
        return pointInPolygon(p, poly) ? -d : d;
    }

    inline std::vector<Eigen::Vector2d> cellSquare(const OccupancyGridObstacle &g, int col, int row)
    {
        const Eigen::Vector2d lo = g.origin + g.resolution * Eigen::Vector2d(col, row);
        const double r = g.resolution;
        return {lo, lo + Eigen::Vector2d(r, 0), lo + Eigen::Vector2d(r, r), lo + Eigen::Vector2d(0, r)};
    }

    /**
     * Distance from a circle to one obstacle: exact when positive, <= 0 exactly when they overlap (for
     * grids the value in collision is only a sign).
     */
    inline double circleObstacleDistance(const Circle &c, const StaticObstacle &obstacle)
    {
        if (const auto *disk = std::get_if<DiskObstacle>(&obstacle))
            return (c.centre - disk->centre).norm() - disk->radius - c.radius;
        if (const auto *pts = std::get_if<PointsObstacle>(&obstacle))
        {
            double d = std::numeric_limits<double>::infinity();
            for (const auto &p : pts->points)
                d = std::min(d, (c.centre - p).norm() - pts->radius - c.radius);
            return d;
        }
        if (const auto *poly = std::get_if<PolygonObstacle>(&obstacle))
            return pointPolygonSignedDistance(c.centre, poly->vertices) - c.radius;
        const auto &g = std::get<OccupancyGridObstacle>(obstacle);
        double d = std::numeric_limits<double>::infinity();
        for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
                if (g.isOccupied(col, row))
                    d = std::min(d, std::max(0.0, pointPolygonSignedDistance(c.centre, cellSquare(g, col, row))));
        return d - c.radius;
    }

    /** Signed distance of the footprint's exact rectangle at \e pose to the bounds edges (< 0: it sticks out). */
    inline double rectangleBoundsDistance(const CircleFootprint &fp, const Pose2 &pose, const Bounds &b)
    {
        const Eigen::Vector2d p(pose.x, pose.y), u(std::cos(pose.theta), std::sin(pose.theta)), n(-u.y(), u.x());
        double d = std::numeric_limits<double>::infinity();
        for (double along : {-0.5, 0.5})
            for (double across : {-0.5, 0.5})
            {
                const Eigen::Vector2d q = p + along * fp.length() * u + across * fp.width() * n;
                d = std::min({d, q.x() - b.xmin, b.xmax - q.x(), q.y() - b.ymin, b.ymax - q.y()});
            }
        return d;
    }

    /**
     * Oracle clearance of a pose: the circles, radii grown by \e inflation, against the obstacles, and the
     * exact rectangle, to be kept \e inflation inside, against the bounds. Exact when positive.
     */
    inline double footprintClearance(const CircleFootprint &fp, const Pose2 &pose, const Bounds &b,
                                     const std::vector<StaticObstacle> &obstacles, double inflation = 0.0)
    {
        double d = rectangleBoundsDistance(fp, pose, b) - inflation;
        for (Circle c : fp.circlesAt(pose))
        {
            c.radius += inflation;
            for (const auto &o : obstacles)
                d = std::min(d, circleObstacleDistance(c, o));
        }
        return d;
    }

    inline bool segmentsIntersect(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                                  const Eigen::Vector2d &d)
    {
        const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
        const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
        if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0)
            return true;
        const double eps = 1e-12;
        return pointSegmentDistance(c, a, b) < eps || pointSegmentDistance(d, a, b) < eps ||
               pointSegmentDistance(a, c, d) < eps || pointSegmentDistance(b, c, d) < eps;
    }

    /** Two simple polygons (closed regions) overlap. */
    inline bool polygonsOverlap(const std::vector<Eigen::Vector2d> &p, const std::vector<Eigen::Vector2d> &q)
    {
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < q.size(); ++j)
                if (segmentsIntersect(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()]))
                    return true;
        return pointInPolygon(p[0], q) || pointInPolygon(q[0], p);
    }

    /** The exact rectangle (given by its corners) overlaps the obstacle. */
    inline bool rectangleHits(const std::vector<Eigen::Vector2d> &rect, const StaticObstacle &obstacle)
    {
        if (const auto *disk = std::get_if<DiskObstacle>(&obstacle))
            return pointPolygonSignedDistance(disk->centre, rect) <= disk->radius;
        if (const auto *pts = std::get_if<PointsObstacle>(&obstacle))
        {
            for (const auto &p : pts->points)
                if (pointPolygonSignedDistance(p, rect) <= pts->radius)
                    return true;
            return false;
        }
        if (const auto *poly = std::get_if<PolygonObstacle>(&obstacle))
            return polygonsOverlap(rect, poly->vertices);
        const auto &g = std::get<OccupancyGridObstacle>(obstacle);
        for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
                if (g.isOccupied(col, row) && polygonsOverlap(rect, cellSquare(g, col, row)))
                    return true;
        return false;
    }

    inline bool rectangleOutOfBounds(const std::vector<Eigen::Vector2d> &rect, const Bounds &b)
    {
        for (const auto &p : rect)
            if (p.x() < b.xmin || p.x() > b.xmax || p.y() < b.ymin || p.y() > b.ymax)
                return true;
        return false;
    }
} // namespace lastmile::test
