#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace lastmile
{
    /** \brief A triangle in the plane, vertices counter-clockwise. */
    using Triangle2 = std::array<Eigen::Vector2d, 3>;

    /** \brief Signed area of a polygon: positive when its vertices run counter-clockwise. */
    double polygonSignedArea(const std::vector<Eigen::Vector2d> &vertices);

    /**
     * \brief Remove repeated and collinear vertices (including zero-width spikes); the region is unchanged.
     *
     * Collinearity is judged relative to the polygon's size, so that rounding in the input does not leave
     * slivers that the ear clipper would have to reject.
     */
    std::vector<Eigen::Vector2d> cleanPolygon(const std::vector<Eigen::Vector2d> &vertices);

    /** \brief True when no two non-adjacent edges touch and adjacent edges meet only at their shared vertex. */
    bool isSimplePolygon(const std::vector<Eigen::Vector2d> &vertices);

    /**
     * \brief Triangulate a simple polygon (convex or not, either orientation) by ear clipping.
     *
     * The triangles do not overlap and their union is exactly the polygon (area is conserved up to
     * rounding). Throws std::invalid_argument, with the reason, when the polygon has fewer than three
     * distinct non-collinear vertices, a non-finite coordinate, or is not simple.
     */
    std::vector<Triangle2> triangulatePolygon(const std::vector<Eigen::Vector2d> &vertices);
} // namespace lastmile
