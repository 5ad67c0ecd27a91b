#include "lastmile/core/Geometry2D.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    namespace
    {
        int sign(double v)
        {
            return (v > 0.0) - (v < 0.0);
        }

        /** p is on the closed segment [a, b], given that a, b, p are collinear. */
        bool onCollinearSegment(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &p)
        {
            return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
                   std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
        }

        bool pointOnSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
        {
            return orient2(a, b, p) == 0.0 && onCollinearSegment(a, b, p);
        }

        RectangleCorners boxCorners(double xmin, double ymin, double xmax, double ymax)
        {
            return {Eigen::Vector2d(xmin, ymin), Eigen::Vector2d(xmax, ymin), Eigen::Vector2d(xmax, ymax),
                    Eigen::Vector2d(xmin, ymax)};
        }

        void requireFinite(const RectangleCorners &r)
        {
            for (const Eigen::Vector2d &c : r)
                if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
                    throw std::invalid_argument("rectangle corner is not a finite point");
        }

        /** Column/row window of grid cells, clamped so that the int conversion is always defined. */
        struct CellWindow
        {
            long c0, c1, r0, r1;
        };

        CellWindow cellsUnder(const RectangleCorners &r, const OccupancyGridObstacle &g)
        {
            double x0 = r[0].x(), x1 = r[0].x(), y0 = r[0].y(), y1 = r[0].y();
            for (const Eigen::Vector2d &c : r)
            {
                x0 = std::min(x0, c.x());
                x1 = std::max(x1, c.x());
                y0 = std::min(y0, c.y());
                y1 = std::max(y1, c.y());
            }
            // One extra cell each side: a rectangle exactly on a cell border touches both neighbours.
            auto index = [&](double v, double o, int n)
            { return static_cast<long>(std::clamp(std::floor((v - o) / g.resolution), -2.0, n + 1.0)); };
            return {index(x0, g.origin.x(), g.cols) - 1, index(x1, g.origin.x(), g.cols) + 1,
                    index(y0, g.origin.y(), g.rows) - 1, index(y1, g.origin.y(), g.rows) + 1};
        }

        RectangleCorners cellBox(const OccupancyGridObstacle &g, long col, long row)
        {
            const double x = g.origin.x() + static_cast<double>(col) * g.resolution;
            const double y = g.origin.y() + static_cast<double>(row) * g.resolution;
            return boxCorners(x, y, x + g.resolution, y + g.resolution);
        }

        /**
         * \e r turned by -g.yaw about g.origin: where it lies relative to the grid as if the grid were
         * not turned (distances and contacts are the same). \e r itself when yaw is 0.
         */
        RectangleCorners alignedWithGrid(const RectangleCorners &r, const OccupancyGridObstacle &g)
        {
            if (g.yaw == 0.0)
                return r;
            const double c = std::cos(g.yaw), s = std::sin(g.yaw);
            RectangleCorners out;
            for (std::size_t i = 0; i < r.size(); ++i)
            {
                const Eigen::Vector2d d = r[i] - g.origin;
                out[i] = g.origin + Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
            }
            return out;
        }

        bool rectangleHitsGrid(const RectangleCorners &turned, const OccupancyGridObstacle &g)
        {
            const RectangleCorners r = alignedWithGrid(turned, g);
            const CellWindow w = cellsUnder(r, g);
            for (long row = std::max(0L, w.r0); row <= std::min<long>(g.rows - 1, w.r1); ++row)
                for (long col = std::max(0L, w.c0); col <= std::min<long>(g.cols - 1, w.c1); ++col)
                    if (g.isOccupied(static_cast<int>(col), static_cast<int>(row)) &&
                        polygonsIntersect(r, cellBox(g, col, row)))
                        return true;
            return false;
        }

        /**
         * Exact distance to the nearest occupied cell, searched in square rings around the cells
         * under the rectangle: every cell outside ring k is at least (k + 1) resolutions away, so the
         * search stops as soon as the best distance found is no more than that bound.
         */
        double gridClearance(const RectangleCorners &turned, const OccupancyGridObstacle &g, double cap)
        {
            const RectangleCorners r = alignedWithGrid(turned, g);
            double best = cap;
            if (g.cols <= 0 || g.rows <= 0)
                return best;
            const CellWindow w = cellsUnder(r, g);
            for (long k = 0;; ++k)
            {
                const long c0 = w.c0 - k, c1 = w.c1 + k, r0 = w.r0 - k, r1 = w.r1 + k;
                for (long row = std::max(0L, r0); row <= std::min<long>(g.rows - 1, r1); ++row)
                    for (long col = std::max(0L, c0); col <= std::min<long>(g.cols - 1, c1); ++col)
                    {
                        const bool inner = k > 0 && col > c0 && col < c1 && row > r0 && row < r1;
                        if (inner || !g.isOccupied(static_cast<int>(col), static_cast<int>(row)))
                            continue;
                        best = std::min(best, polygonPolygonDistance(r, cellBox(g, col, row)));
                    }
                const double outsideBound = static_cast<double>(k + 1) * g.resolution;
                const bool coversGrid = c0 <= 0 && r0 <= 0 && c1 >= g.cols - 1 && r1 >= g.rows - 1;
                if (best <= outsideBound || coversGrid)
                    return best;
            }
        }
    } // namespace

    RectangleCorners orientedRectangle(const Pose2 &pose, double length, double width)
    {
        return orientedRectangle(Eigen::Vector2d(pose.x, pose.y),
                                 Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta)), length, width);
    }

    RectangleCorners orientedRectangle(const Eigen::Vector2d &c, const Eigen::Vector2d &u, double length, double width)
    {
        const Eigen::Vector2d n(-u.y(), u.x());
        const double hl = 0.5 * length, hw = 0.5 * width;
        return {c - hl * u - hw * n, c + hl * u - hw * n, c + hl * u + hw * n, c - hl * u + hw * n};
    }

    bool segmentsIntersect(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                           const Eigen::Vector2d &b1)
    {
        const int d1 = sign(orient2(b0, b1, a0)), d2 = sign(orient2(b0, b1, a1));
        const int d3 = sign(orient2(a0, a1, b0)), d4 = sign(orient2(a0, a1, b1));
        if (d1 * d2 < 0 && d3 * d4 < 0)
            return true; // proper crossing
        return (d1 == 0 && onCollinearSegment(b0, b1, a0)) || (d2 == 0 && onCollinearSegment(b0, b1, a1)) ||
               (d3 == 0 && onCollinearSegment(a0, a1, b0)) || (d4 == 0 && onCollinearSegment(a0, a1, b1));
    }

    double pointSegmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
    {
        const Eigen::Vector2d ab = b - a;
        const double len2 = ab.squaredNorm();
        if (len2 == 0.0)
            return (p - a).norm();
        const double u = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
        return (p - (a + u * ab)).norm();
    }

    double segmentSegmentDistance(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                                  const Eigen::Vector2d &b1)
    {
        if (segmentsIntersect(a0, a1, b0, b1))
            return 0.0;
        // Disjoint segments: the closest pair always involves an endpoint of one of them.
        return std::min({pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                         pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
    }

    double polygonSignedArea2(PolygonView polygon)
    {
        double a = 0.0;
        for (std::size_t i = 0; i < polygon.size(); ++i)
            a += cross2(polygon[i], polygon.next(i));
        return a;
    }

    bool isSimplePolygon(PolygonView polygon)
    {
        const std::size_t n = polygon.size();
        if (n < 3 || polygonSignedArea2(polygon) == 0.0)
            return false;
        for (std::size_t i = 0; i < n; ++i)
            if (polygon[i] == polygon.next(i))
                return false; // zero-length edge
        for (std::size_t i = 0; i < n; ++i)
        {
            // Neighbouring edges i and i+1 share vertex i+1; they may only overlap when collinear and
            // folding back on each other.
            const Eigen::Vector2d &a = polygon[i], &b = polygon.next(i), &c = polygon.next((i + 1) % n);
            if (orient2(a, b, c) == 0.0 && (b - a).dot(c - b) < 0.0)
                return false;
            for (std::size_t j = i + 2; j < n; ++j)
            {
                if (i == 0 && j == n - 1)
                    continue; // edge n-1 neighbours edge 0
                if (segmentsIntersect(a, b, polygon[j], polygon.next(j)))
                    return false;
            }
        }
        return true;
    }

    Eigen::Vector2d OccupancyGridObstacle::gridToWorld(double col, double row) const
    {
        const double c = std::cos(yaw), s = std::sin(yaw);
        const double u = col * resolution, v = row * resolution;
        return origin + Eigen::Vector2d(c * u - s * v, s * u + c * v);
    }

    std::vector<Eigen::Vector2d> mergeNearVertices(const std::vector<Eigen::Vector2d> &ring, double tolerance)
    {
        std::vector<Eigen::Vector2d> out;
        for (const Eigen::Vector2d &v : ring)
            if (out.empty() || !((v - out.back()).norm() < tolerance))
                out.push_back(v);
        while (out.size() > 1 && (out.back() - out.front()).norm() < tolerance)
            out.pop_back();
        return out;
    }

    bool pointInPolygon(const Eigen::Vector2d &p, PolygonView polygon)
    {
        bool inside = false;
        for (std::size_t i = 0; i < polygon.size(); ++i)
        {
            const Eigen::Vector2d &a = polygon[i], &b = polygon.next(i);
            if (pointOnSegment(p, a, b))
                return true;
            // Crossing number with a ray to +x; the half-open rule counts a vertex on the ray once.
            if ((a.y() > p.y()) != (b.y() > p.y()))
            {
                const double xCross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
                if (p.x() < xCross)
                    inside = !inside;
            }
        }
        return inside;
    }

    double pointPolygonBoundaryDistance(const Eigen::Vector2d &p, PolygonView polygon)
    {
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < polygon.size(); ++i)
            d = std::min(d, pointSegmentDistance(p, polygon[i], polygon.next(i)));
        return d;
    }

    double pointPolygonDistance(const Eigen::Vector2d &p, PolygonView polygon)
    {
        return pointInPolygon(p, polygon) ? 0.0 : pointPolygonBoundaryDistance(p, polygon);
    }

    bool polygonsIntersect(PolygonView a, PolygonView b)
    {
        if (a.size() == 0 || b.size() == 0)
            return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            for (std::size_t j = 0; j < b.size(); ++j)
                if (segmentsIntersect(a[i], a.next(i), b[j], b.next(j)))
                    return true;
        // Boundaries disjoint: they meet only if one lies wholly inside the other.
        return pointInPolygon(a[0], b) || pointInPolygon(b[0], a);
    }

    double polygonPolygonDistance(PolygonView a, PolygonView b)
    {
        if (polygonsIntersect(a, b))
            return 0.0;
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < a.size(); ++i)
            for (std::size_t j = 0; j < b.size(); ++j)
                d = std::min(d, segmentSegmentDistance(a[i], a.next(i), b[j], b.next(j)));
        return d;
    }

    bool polygonIntersectsDisk(PolygonView polygon, const Eigen::Vector2d &centre, double radius)
    {
        return pointPolygonDistance(centre, polygon) <= radius;
    }

    double polygonDiskDistance(PolygonView polygon, const Eigen::Vector2d &centre, double radius)
    {
        return std::max(0.0, pointPolygonDistance(centre, polygon) - radius);
    }

    bool polygonIntersectsBox(PolygonView polygon, double xmin, double ymin, double xmax, double ymax)
    {
        return polygonsIntersect(polygon, boxCorners(xmin, ymin, xmax, ymax));
    }

    double polygonBoxDistance(PolygonView polygon, double xmin, double ymin, double xmax, double ymax)
    {
        return polygonPolygonDistance(polygon, boxCorners(xmin, ymin, xmax, ymax));
    }

    double diskDiskDistance(const Eigen::Vector2d &c0, double r0, const Eigen::Vector2d &c1, double r1)
    {
        return std::max(0.0, (c1 - c0).norm() - r0 - r1);
    }

    bool polygonInsideBounds(PolygonView polygon, const Bounds &bounds)
    {
        for (std::size_t i = 0; i < polygon.size(); ++i)
        {
            const Eigen::Vector2d &v = polygon[i];
            if (!(v.x() >= bounds.xmin && v.x() <= bounds.xmax && v.y() >= bounds.ymin && v.y() <= bounds.ymax))
                return false;
        }
        return true;
    }

    bool rectangleHitsStaticObstacle(const RectangleCorners &rectangle, const Scenario &scenario)
    {
        requireFinite(rectangle);
        for (const StaticObstacle &obstacle : scenario.staticObstacles)
        {
            const bool hit = std::visit(
                [&](const auto &o) -> bool
                {
                    using T = std::decay_t<decltype(o)>;
                    if constexpr (std::is_same_v<T, DiskObstacle>)
                        return polygonIntersectsDisk(rectangle, o.centre, o.radius);
                    else if constexpr (std::is_same_v<T, PolygonObstacle>)
                        return polygonsIntersect(rectangle, o.vertices);
                    else if constexpr (std::is_same_v<T, PointsObstacle>)
                        return std::any_of(o.points.begin(), o.points.end(),
                                           [&](const Eigen::Vector2d &p)
                                           { return polygonIntersectsDisk(rectangle, p, o.radius); });
                    else
                        return rectangleHitsGrid(rectangle, o);
                },
                obstacle);
            if (hit)
                return true;
        }
        return false;
    }

    bool rectangleHitsStaticObstacle(const Pose2 &pose, const Scenario &scenario)
    {
        return rectangleHitsStaticObstacle(orientedRectangle(pose, scenario.vehicle.length, scenario.vehicle.width),
                                           scenario);
    }

    double rectangleStaticClearance(const RectangleCorners &rectangle, const Scenario &scenario, double cap)
    {
        requireFinite(rectangle);
        double best = cap;
        for (const StaticObstacle &obstacle : scenario.staticObstacles)
        {
            std::visit(
                [&](const auto &o)
                {
                    using T = std::decay_t<decltype(o)>;
                    if constexpr (std::is_same_v<T, DiskObstacle>)
                        best = std::min(best, polygonDiskDistance(rectangle, o.centre, o.radius));
                    else if constexpr (std::is_same_v<T, PolygonObstacle>)
                        best = std::min(best, polygonPolygonDistance(rectangle, o.vertices));
                    else if constexpr (std::is_same_v<T, PointsObstacle>)
                        for (const Eigen::Vector2d &p : o.points)
                            best = std::min(best, polygonDiskDistance(rectangle, p, o.radius));
                    else
                        best = std::min(best, gridClearance(rectangle, o, best));
                },
                obstacle);
        }
        return best;
    }
} // namespace lastmile
