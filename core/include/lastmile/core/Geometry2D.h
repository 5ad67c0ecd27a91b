#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    struct Bounds;
    struct Scenario;

    /*
     * Exact planar geometry: no sampling, no inflation, no approximation beyond floating point.
     * These functions are the project's independent oracles and the simulator's collision judge,
     * so they are written to be simple and obviously right rather than fast (brute force over edges).
     *
     * Conventions: every shape is a CLOSED set (its boundary belongs to it), so touching counts as
     * intersecting and a distance of 0 means "touching or overlapping". Polygons are simple, of
     * either orientation, convex or not; a rectangle is the 4-vertex polygon of its corners.
     */

    /** \brief Corners of an oriented rectangle, counter-clockwise (as CircleFootprint::rectangleCorners). */
    using RectangleCorners = std::array<Eigen::Vector2d, 4>;

    /**
     * \brief A read-only view of a vertex list: a polygon (closed, last vertex joins the first) or a
     * point set. Implicitly made from a std::vector or a RectangleCorners, so every polygon function
     * takes either.
     */
    class PolygonView
    {
    public:
        PolygonView(const std::vector<Eigen::Vector2d> &v) : data_(v.data()), size_(v.size()) {}
        PolygonView(const RectangleCorners &c) : data_(c.data()), size_(c.size()) {}
        PolygonView(const Eigen::Vector2d *data, std::size_t size) : data_(data), size_(size) {}

        std::size_t size() const { return size_; }
        const Eigen::Vector2d &operator[](std::size_t i) const { return data_[i]; }
        /** \brief Vertex i + 1, wrapping round: the end of edge i. */
        const Eigen::Vector2d &next(std::size_t i) const { return data_[(i + 1) % size_]; }

    private:
        const Eigen::Vector2d *data_;
        std::size_t size_;
    };

    /** \brief z component of the cross product a x b. */
    inline double cross2(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
    {
        return a.x() * b.y() - a.y() * b.x();
    }

    /** \brief Orientation of (a, b, c): > 0 counter-clockwise, < 0 clockwise, 0 collinear. */
    inline double orient2(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
    {
        return cross2(b - a, c - a);
    }

    /** \brief The corners of the length x width rectangle centred on \e pose, counter-clockwise. */
    RectangleCorners orientedRectangle(const Pose2 &pose, double length, double width);

    /** \brief orientedRectangle() for a pose given as its centre and unit heading vector \e axis. */
    RectangleCorners orientedRectangle(const Eigen::Vector2d &centre, const Eigen::Vector2d &axis, double length,
                                       double width);

    /** \brief True when closed segments [a0, a1] and [b0, b1] share a point (touching counts). */
    bool segmentsIntersect(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                           const Eigen::Vector2d &b1);

    /** \brief Euclidean distance from \e p to the closed segment [a, b] (a == b allowed). */
    double pointSegmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b);

    /** \brief Distance between two closed segments; 0 when they intersect. */
    double segmentSegmentDistance(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                                  const Eigen::Vector2d &b1);

    /** \brief Twice the signed area: > 0 for counter-clockwise vertex order. */
    double polygonSignedArea2(PolygonView polygon);

    /**
     * \brief True for a simple polygon: at least 3 vertices, non-zero area, no two edges meeting
     * except neighbours at their shared vertex (so no self-crossing, no repeated vertex, no spike
     * folding back along an edge).
     */
    bool isSimplePolygon(PolygonView polygon);

    /**
     * \brief A vertex ring as map data writes it, made a plain polygon: each vertex closer than
     * \e tolerance to the last one kept is dropped (a repeated or rounded vertex), and so is every
     * last vertex closer than \e tolerance to the first (a ring written closed, as GeoJSON and SVG do).
     */
    std::vector<Eigen::Vector2d> mergeNearVertices(const std::vector<Eigen::Vector2d> &ring, double tolerance);

    /** \brief True when \e p is inside or on the boundary of the polygon (even-odd rule). */
    bool pointInPolygon(const Eigen::Vector2d &p, PolygonView polygon);

    /** \brief Distance from \e p to the polygon's boundary (positive inside and outside). */
    double pointPolygonBoundaryDistance(const Eigen::Vector2d &p, PolygonView polygon);

    /** \brief Distance from \e p to the polygon as a filled region: 0 inside or on it. */
    double pointPolygonDistance(const Eigen::Vector2d &p, PolygonView polygon);

    /** \brief True when the two filled polygons share a point (edges cross or touch, or one contains the other). */
    bool polygonsIntersect(PolygonView a, PolygonView b);

    /** \brief Distance between two filled polygons: 0 when they intersect. */
    double polygonPolygonDistance(PolygonView a, PolygonView b);

    /** \brief True when the filled polygon and the closed disk share a point. */
    bool polygonIntersectsDisk(PolygonView polygon, const Eigen::Vector2d &centre, double radius);

    /** \brief Distance between the filled polygon and the disk: 0 when they intersect. */
    double polygonDiskDistance(PolygonView polygon, const Eigen::Vector2d &centre, double radius);

    /** \brief True when the filled polygon and the closed axis-aligned box [xmin, xmax] x [ymin, ymax] meet. */
    bool polygonIntersectsBox(PolygonView polygon, double xmin, double ymin, double xmax, double ymax);

    /** \brief Distance between the filled polygon and the axis-aligned box: 0 when they intersect. */
    double polygonBoxDistance(PolygonView polygon, double xmin, double ymin, double xmax, double ymax);

    /** \brief Distance between two closed disks: 0 when they intersect. */
    double diskDiskDistance(const Eigen::Vector2d &c0, double r0, const Eigen::Vector2d &c1, double r1);

    /** \brief True when every vertex (hence the whole polygon) lies in the closed box \e bounds. */
    bool polygonInsideBounds(PolygonView polygon, const Bounds &bounds);

    // Rectangle wrappers: a rectangle is its 4 corners, so these just name the common questions.

    /** \brief True when the rectangle and the disk share a point. */
    inline bool rectangleIntersectsDisk(const RectangleCorners &r, const Eigen::Vector2d &c, double radius)
    {
        return polygonIntersectsDisk(r, c, radius);
    }
    /** \brief True when the rectangle and the (possibly non-convex) polygon share a point. */
    inline bool rectangleIntersectsPolygon(const RectangleCorners &r, PolygonView polygon)
    {
        return polygonsIntersect(r, polygon);
    }
    /** \brief True when the two rectangles share a point. */
    inline bool rectanglesIntersect(const RectangleCorners &a, const RectangleCorners &b)
    {
        return polygonsIntersect(a, b);
    }
    /** \brief True when the rectangle and the axis-aligned cell [xmin, xmax] x [ymin, ymax] share a point. */
    inline bool rectangleIntersectsCell(const RectangleCorners &r, double xmin, double ymin, double xmax, double ymax)
    {
        return polygonIntersectsBox(r, xmin, ymin, xmax, ymax);
    }
    /** \brief True when the whole rectangle lies in the closed \e bounds. */
    inline bool rectangleInsideBounds(const RectangleCorners &r, const Bounds &bounds)
    {
        return polygonInsideBounds(r, bounds);
    }

    /**
     * \brief True when the rectangle touches or overlaps any static obstacle of the list (disk,
     * polygon, points, occupied occupancy-grid cell). Brute force over every obstacle; for a grid,
     * over the cells under the rectangle's bounding box.
     */
    bool rectangleHitsStaticObstacle(const RectangleCorners &rectangle, const Scenario &scenario);

    /** \brief The scenario vehicle's exact footprint at \e pose against the scenario's static obstacles. */
    bool rectangleHitsStaticObstacle(const Pose2 &pose, const Scenario &scenario);

    /**
     * \brief Exact distance from the rectangle to the nearest static obstacle of the scenario: 0 when
     * touching or overlapping; \e cap (default infinity) when nothing is nearer than \e cap, which
     * also bounds the occupancy-grid search (cells are searched in rings of growing distance).
     */
    double rectangleStaticClearance(const RectangleCorners &rectangle, const Scenario &scenario,
                                    double cap = std::numeric_limits<double>::infinity());
} // namespace lastmile
