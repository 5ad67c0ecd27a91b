#include "lastmile/ompl_ext/collision/PolygonTriangulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lastmile
{
    namespace
    {
        double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
        {
            return a.x() * b.y() - a.y() * b.x();
        }

        /** Twice the signed area of triangle (a, b, c): > 0 when counter-clockwise. */
        double orient(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
        {
            return cross(b - a, c - a);
        }

        bool onSegment(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &p)
        {
            return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
                   std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
        }

        int sign(double v)
        {
            return (v > 0.0) - (v < 0.0);
        }

        /** Closed segments [a, b] and [c, d] share a point. */
        bool segmentsTouch(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                           const Eigen::Vector2d &d)
        {
            const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
            const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
            if (o1 != o2 && o3 != o4)
                return true;
            return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
                   (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
        }

        /** p in the closed triangle (a, b, c), which is counter-clockwise. */
        bool inTriangle(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                        const Eigen::Vector2d &p)
        {
            return orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0;
        }
    } // namespace

    double polygonSignedArea(const std::vector<Eigen::Vector2d> &vertices)
    {
        double twice = 0.0;
        for (std::size_t i = 0; i < vertices.size(); ++i)
            twice += cross(vertices[i], vertices[(i + 1) % vertices.size()]);
        return 0.5 * twice;
    }

    std::vector<Eigen::Vector2d> cleanPolygon(const std::vector<Eigen::Vector2d> &vertices)
    {
        std::vector<Eigen::Vector2d> out = vertices;
        double scale = 0.0;
        for (const auto &v : vertices)
            scale = std::max(scale, v.cwiseAbs().maxCoeff());
        // Relative thresholds: a duplicate is closer than 1e-12 of the polygon's size, a collinear vertex
        // turns by less than 1e-12 rad.
        const double duplicateTol = 1e-12 * std::max(scale, 1e-300);
        bool changed = true;
        while (changed && out.size() >= 3)
        {
            changed = false;
            for (std::size_t i = 0; i < out.size() && out.size() >= 3; ++i)
            {
                const std::size_t n = out.size();
                const Eigen::Vector2d &prev = out[(i + n - 1) % n];
                const Eigen::Vector2d &cur = out[i];
                const Eigen::Vector2d &next = out[(i + 1) % n];
                const Eigen::Vector2d e1 = cur - prev, e2 = next - cur;
                const bool duplicate = e1.norm() <= duplicateTol;
                const bool collinear = std::abs(cross(e1, e2)) <= 1e-12 * e1.norm() * e2.norm();
                if (duplicate || collinear)
                {
                    out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
                    changed = true;
                    --i;
                }
            }
        }
        if (out.size() < 3)
            out.clear();
        return out;
    }

    bool isSimplePolygon(const std::vector<Eigen::Vector2d> &v)
    {
        const std::size_t n = v.size();
        if (n < 3)
            return false;
        for (std::size_t i = 0; i < n; ++i)
        {
            const Eigen::Vector2d &a = v[i], &b = v[(i + 1) % n];
            if (a == b)
                return false;
            for (std::size_t j = i + 1; j < n; ++j)
            {
                const Eigen::Vector2d &c = v[j], &d = v[(j + 1) % n];
                const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if (!adjacent)
                {
                    if (segmentsTouch(a, b, c, d))
                        return false;
                    continue;
                }
                // Adjacent edges share one vertex; they must not fold back over each other.
                const Eigen::Vector2d &shared = (j == i + 1) ? b : a;
                const Eigen::Vector2d &p = (j == i + 1) ? a : b;
                const Eigen::Vector2d &q = (j == i + 1) ? d : c;
                if (orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0)
                    return false;
            }
        }
        return true;
    }

    std::vector<Triangle2> triangulatePolygon(const std::vector<Eigen::Vector2d> &vertices)
    {
        if (vertices.size() < 3)
            throw std::invalid_argument("polygon has " + std::to_string(vertices.size()) +
                                        " vertices, at least 3 are needed");
        for (const auto &v : vertices)
            if (!v.allFinite())
                throw std::invalid_argument("polygon has a non-finite vertex coordinate");
        std::vector<Eigen::Vector2d> poly = cleanPolygon(vertices);
        if (poly.size() < 3)
            throw std::invalid_argument("polygon has zero area (fewer than 3 distinct non-collinear vertices)");
        if (!isSimplePolygon(poly))
            throw std::invalid_argument("polygon is not simple (its edges cross or touch)");
        if (polygonSignedArea(poly) < 0.0)
            std::reverse(poly.begin(), poly.end());

        std::vector<std::size_t> ring(poly.size());
        for (std::size_t i = 0; i < ring.size(); ++i)
            ring[i] = i;
        std::vector<Triangle2> triangles;
        triangles.reserve(poly.size() - 2);
        std::size_t sinceLastClip = 0;
        std::size_t i = 0;
        while (ring.size() > 3)
        {
            const std::size_t n = ring.size();
            i %= n;
            const Eigen::Vector2d &a = poly[ring[(i + n - 1) % n]];
            const Eigen::Vector2d &b = poly[ring[i]];
            const Eigen::Vector2d &c = poly[ring[(i + 1) % n]];
            const double o = orient(a, b, c);
            bool clip = false;
            bool emit = false;
            if (o == 0.0 && (a - b).dot(c - b) < 0.0)
                clip = true; // straight vertex left by earlier clips: drop it, no area lost
            else if (o > 0.0)
            {
                clip = true;
                emit = true;
                for (std::size_t k = 0; k + 3 < n && clip; ++k)
                {
                    const std::size_t r = ring[(i + 2 + k) % n];
                    clip = !inTriangle(a, b, c, poly[r]);
                }
            }
            if (clip)
            {
                if (emit)
                    triangles.push_back({a, b, c});
                ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
                sinceLastClip = 0;
                continue;
            }
            ++i;
            if (++sinceLastClip > n)
                throw std::invalid_argument("polygon triangulation found no ear (polygon is not simple?)");
        }
        const Eigen::Vector2d &a = poly[ring[0]], &b = poly[ring[1]], &c = poly[ring[2]];
        if (orient(a, b, c) > 0.0)
            triangles.push_back({a, b, c});
        return triangles;
    }
} // namespace lastmile
