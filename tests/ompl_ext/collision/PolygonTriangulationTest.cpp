#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "lastmile/ompl_ext/collision/PolygonTriangulation.h"

#include "ExactGeometry.h"
#include "RandomWorlds.h"

using namespace lastmile;

namespace
{
    double triangleArea(const Triangle2 &t)
    {
        return 0.5 * test::cross2(t[1] - t[0], t[2] - t[0]);
    }

    bool inClosedTriangle(const Triangle2 &t, const Eigen::Vector2d &p, double eps)
    {
        for (int i = 0; i < 3; ++i)
        {
            const Eigen::Vector2d e = t[(i + 1) % 3] - t[i];
            if (test::cross2(e, p - t[i]) < -eps * e.norm())
                return false;
        }
        return true;
    }

    /** Area conserved, triangles counter-clockwise, and dense sampling: a point is in the polygon iff in a triangle. */
    void expectExactCover(const std::vector<Eigen::Vector2d> &poly, std::mt19937 &rng)
    {
        const auto triangles = triangulatePolygon(poly);
        double area = 0.0;
        for (const auto &t : triangles)
        {
            EXPECT_GT(triangleArea(t), 0.0);
            area += triangleArea(t);
        }
        EXPECT_NEAR(area, std::abs(polygonSignedArea(poly)), 1e-9 * std::max(1.0, area));
        Eigen::Vector2d lo = poly[0], hi = poly[0];
        for (const auto &v : poly)
        {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
        }
        std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
        for (int k = 0; k < 400; ++k)
        {
            const Eigen::Vector2d p(ux(rng), uy(rng));
            const double sd = test::pointPolygonSignedDistance(p, poly);
            if (std::abs(sd) < 1e-9)
                continue;
            bool covered = false;
            for (const auto &t : triangles)
                covered = covered || inClosedTriangle(t, p, 1e-12);
            EXPECT_EQ(covered, sd < 0.0) << "point (" << p.transpose() << ")";
        }
    }
} // namespace

TEST(PolygonTriangulation, ConvexSquareGivesTwoTriangles)
{
    const std::vector<Eigen::Vector2d> square{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    const auto triangles = triangulatePolygon(square);
    ASSERT_EQ(triangles.size(), 2u);
    EXPECT_DOUBLE_EQ(triangleArea(triangles[0]) + triangleArea(triangles[1]), 2.0);
}

TEST(PolygonTriangulation, NonConvexShapesEitherOrientation)
{
    std::mt19937 rng(7);
    // U shape, L shape, a comb and a spiral-ish hook.
    std::vector<std::vector<Eigen::Vector2d>> shapes{
        {{0, 0}, {6, 0}, {6, 5}, {5, 5}, {5, 1}, {1, 1}, {1, 5}, {0, 5}},
        {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}},
        {{0, 0},
         {7, 0},
         {7, 3},
         {6, 3},
         {6, 1},
         {5, 1},
         {5, 3},
         {4, 3},
         {4, 1},
         {3, 1},
         {3, 3},
         {2, 3},
         {2, 1},
         {1, 1},
         {1, 3},
         {0, 3}},
        {{0, 0}, {5, 0}, {5, 5}, {1, 5}, {1, 2}, {3, 2}, {3, 3}, {2, 3}, {2, 4}, {4, 4}, {4, 1}, {0, 1}}};
    for (auto shape : shapes)
    {
        expectExactCover(shape, rng);
        std::reverse(shape.begin(), shape.end());
        expectExactCover(shape, rng);
    }
}

TEST(PolygonTriangulation, RandomStarPolygonsAreCoveredExactly)
{
    for (unsigned seed = 0; seed < 100; ++seed)
    {
        std::mt19937 rng(seed);
        std::uniform_int_distribution<int> n(3, 30);
        const auto poly = test::randomStarPolygon(rng, Eigen::Vector2d(seed, -1.0), 0.2, 4.0, n(rng), seed % 2 == 1);
        SCOPED_TRACE(seed);
        expectExactCover(poly.vertices, rng);
    }
}

TEST(PolygonTriangulation, CollinearAndRepeatedVerticesAreHarmless)
{
    std::mt19937 rng(3);
    const std::vector<Eigen::Vector2d> poly{{0, 0}, {1, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 2}, {3, 2}, {1.5, 2}, {0, 2}};
    expectExactCover(poly, rng);
    EXPECT_EQ(cleanPolygon(poly).size(), 4u);
}

TEST(PolygonTriangulation, RejectsBadPolygonsWithReasons)
{
    auto message = [](const std::vector<Eigen::Vector2d> &poly)
    {
        try
        {
            triangulatePolygon(poly);
        }
        catch (const std::invalid_argument &e)
        {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({{0, 0}, {1, 0}}).find("at least 3"), std::string::npos);
    EXPECT_NE(message({{0, 0}, {1, 0}, {2, 0}}).find("zero area"), std::string::npos);
    EXPECT_NE(message({{0, 0}, {2, 2}, {2, 0}, {0, 2}}).find("not simple"), std::string::npos); // bow tie
    EXPECT_NE(message({{0, 0}, {NAN, 0}, {0, 1}}).find("non-finite"), std::string::npos);
    // Touching itself at a vertex is not simple either.
    EXPECT_NE(message({{0, 0}, {4, 0}, {2, 2}, {3, 4}, {1, 4}, {2, 2}}).find("not simple"), std::string::npos);
}
