#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/Scenario.h"

using namespace lastmile;
using Eigen::Vector2d;

namespace
{
    // ---- Independent oracles: membership by other formulas, distances by dense boundary sampling ----

    /** Winding number by summed signed angles (independent of the crossing-number test under test). */
    bool insideByWinding(const Vector2d &p, const std::vector<Vector2d> &poly)
    {
        double total = 0.0;
        for (std::size_t i = 0; i < poly.size(); ++i)
        {
            const Vector2d a = poly[i] - p, b = poly[(i + 1) % poly.size()] - p;
            total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
        }
        return std::abs(total) > M_PI; // +-2 pi inside, 0 outside
    }

    /** A shape for the oracle: membership, dense boundary samples and a bounding box. */
    struct Shape
    {
        std::function<bool(const Vector2d &)> contains;
        std::vector<Vector2d> boundary;
        Vector2d lo, hi;
    };

    std::vector<Vector2d> sampleLoop(const std::vector<Vector2d> &poly, double step)
    {
        std::vector<Vector2d> out;
        for (std::size_t i = 0; i < poly.size(); ++i)
        {
            const Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
            const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
            for (int k = 0; k < n; ++k)
                out.push_back(a + (b - a) * (static_cast<double>(k) / n));
        }
        return out;
    }

    void setBox(Shape &s, const std::vector<Vector2d> &pts)
    {
        s.lo = s.hi = pts[0];
        for (const Vector2d &p : pts)
        {
            s.lo = s.lo.cwiseMin(p);
            s.hi = s.hi.cwiseMax(p);
        }
    }

    Shape polygonShape(const std::vector<Vector2d> &poly, double step)
    {
        Shape s;
        s.contains = [poly](const Vector2d &p) { return insideByWinding(p, poly); };
        s.boundary = sampleLoop(poly, step);
        setBox(s, poly);
        return s;
    }

    /** Rectangle membership in its own frame: |u| <= l/2, |v| <= w/2. */
    Shape rectangleShape(const Pose2 &pose, double l, double w, double step)
    {
        const RectangleCorners c = orientedRectangle(pose, l, w);
        Shape s = polygonShape({c.begin(), c.end()}, step);
        s.contains = [pose, l, w](const Vector2d &p)
        {
            const Pose2 q = relativePose(pose, {p.x(), p.y(), 0.0});
            return std::abs(q.x) <= 0.5 * l && std::abs(q.y) <= 0.5 * w;
        };
        return s;
    }

    Shape diskShape(const Vector2d &c, double r, double step)
    {
        Shape s;
        s.contains = [c, r](const Vector2d &p) { return (p - c).norm() <= r; };
        const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * r / step)));
        for (int k = 0; k < n; ++k)
            s.boundary.push_back(c + r * Vector2d(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
        s.lo = c - Vector2d(r, r);
        s.hi = c + Vector2d(r, r);
        return s;
    }

    /** Any grid point (spacing h) in both shapes? */
    bool commonGridPoint(const Shape &a, const Shape &b, double h)
    {
        const Vector2d lo = a.lo.cwiseMax(b.lo), hi = a.hi.cwiseMin(b.hi);
        for (double x = lo.x(); x <= hi.x(); x += h)
            for (double y = lo.y(); y <= hi.y(); y += h)
                if (a.contains({x, y}) && b.contains({x, y}))
                    return true;
        return false;
    }

    double boundarySampleDistance(const Shape &a, const Shape &b)
    {
        double d = INFINITY;
        for (const Vector2d &p : a.boundary)
            for (const Vector2d &q : b.boundary)
                d = std::min(d, (p - q).squaredNorm());
        return std::sqrt(d);
    }

    /**
     * The exact answers (intersects, distance) for shapes a and b agree with the oracle:
     * a common grid point implies intersection; intersection without one means boundaries within a
     * sampling step; disjoint shapes have the boundary-sample distance, to within the step.
     */
    void checkAgainstOracle(const Shape &a, const Shape &b, bool intersects, double distance, double h, double step,
                            const std::string &what)
    {
        const bool common = commonGridPoint(a, b, h);
        const double sampled = boundarySampleDistance(a, b);
        if (common)
        {
            ASSERT_TRUE(intersects) << what;
        }
        if (intersects)
        {
            ASSERT_EQ(distance, 0.0) << what;
            if (!common)
            {
                ASSERT_LE(sampled, step) << what;
            }
        }
        else
        {
            ASSERT_GT(distance, 0.0) << what;
            ASSERT_GE(sampled, distance - 1e-9) << what;
            ASSERT_LE(sampled, distance + step) << what;
        }
    }

    /** A random simple polygon, star-shaped about \e c (often non-convex). */
    std::vector<Vector2d> randomStarPolygon(std::mt19937_64 &rng, const Vector2d &c, double rmax)
    {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const int n = 3 + static_cast<int>(rng() % 9);
        // Jittered angles keep every angular gap below pi, so the polygon is star-shaped about c.
        std::vector<double> angles;
        for (int i = 0; i < n; ++i)
            angles.push_back(2 * M_PI * (i + 0.8 * u(rng)) / n);
        std::vector<Vector2d> poly;
        for (double a : angles)
        {
            const double r = rmax * (0.2 + 0.8 * u(rng));
            poly.push_back(c + r * Vector2d(std::cos(a), std::sin(a)));
        }
        if (rng() % 2)
            std::reverse(poly.begin(), poly.end()); // either orientation
        return poly;
    }

    Pose2 randomPose(std::mt19937_64 &rng, double extent)
    {
        std::uniform_real_distribution<double> p(-extent, extent), a(-M_PI, M_PI);
        return {p(rng), p(rng), a(rng)};
    }

    constexpr double H = 0.02;    // grid spacing of the membership oracle, m
    constexpr double STEP = 0.01; // boundary sample spacing, m
} // namespace

TEST(Geometry2D, SegmentIntersectionHandCases)
{
    const Vector2d o(0, 0), a(2, 0), b(1, 1), c(1, -1);
    EXPECT_TRUE(segmentsIntersect(o, a, b, c));                              // proper crossing
    EXPECT_TRUE(segmentsIntersect(o, a, Vector2d(1, 0), b));                 // T-junction
    EXPECT_TRUE(segmentsIntersect(o, a, a, Vector2d(3, 3)));                 // shared endpoint
    EXPECT_TRUE(segmentsIntersect(o, a, Vector2d(1, 0), Vector2d(3, 0)));    // collinear overlap
    EXPECT_FALSE(segmentsIntersect(o, a, Vector2d(2.5, 0), Vector2d(3, 0))); // collinear, apart
    EXPECT_FALSE(segmentsIntersect(o, a, Vector2d(0, 1), Vector2d(2, 1)));   // parallel
    EXPECT_FALSE(segmentsIntersect(o, a, Vector2d(1, 0.1), b));              // stops short
    EXPECT_TRUE(segmentsIntersect(o, o, o, a));                              // degenerate point on it
    EXPECT_DOUBLE_EQ(segmentSegmentDistance(o, a, Vector2d(3, 1), Vector2d(3, 5)), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(segmentSegmentDistance(o, a, Vector2d(1, 0.5), Vector2d(1, 5)), 0.5);
    EXPECT_EQ(segmentSegmentDistance(o, a, b, c), 0.0);
    EXPECT_DOUBLE_EQ(pointSegmentDistance(Vector2d(1, 3), o, a), 3.0);
    EXPECT_DOUBLE_EQ(pointSegmentDistance(Vector2d(-3, 4), o, a), 5.0);
    EXPECT_DOUBLE_EQ(pointSegmentDistance(Vector2d(-3, 4), o, o), 5.0);
}

TEST(Geometry2D, SegmentsAgainstDenseSampling)
{
    std::mt19937_64 rng(101);
    std::uniform_real_distribution<double> p(-5.0, 5.0);
    for (int c = 0; c < 400; ++c)
    {
        const Vector2d a0(p(rng), p(rng)), a1(p(rng), p(rng)), b0(p(rng), p(rng)), b1(p(rng), p(rng));
        // Oracle: dense samples of segment A, each projected onto B in closed form (clamped foot point).
        const int n = 4000;
        const Vector2d ub = b1 - b0;
        double best = INFINITY;
        for (int i = 0; i <= n; ++i)
        {
            const Vector2d q = a0 + (a1 - a0) * (double(i) / n);
            const double u = std::clamp((q - b0).dot(ub) / ub.squaredNorm(), 0.0, 1.0);
            best = std::min(best, (q - b0 - u * ub).norm());
        }
        const double step = (a1 - a0).norm() / n;
        const double d = segmentSegmentDistance(a0, a1, b0, b1);
        ASSERT_EQ(segmentsIntersect(a0, a1, b0, b1), d == 0.0);
        ASSERT_GE(best, d - 1e-9);
        ASSERT_LE(best, d + step);
    }
}

TEST(Geometry2D, PointInPolygonAgainstWindingNumber)
{
    std::mt19937_64 rng(102);
    std::uniform_real_distribution<double> p(-6.0, 6.0);
    for (int c = 0; c < 200; ++c)
    {
        const std::vector<Vector2d> poly = randomStarPolygon(rng, Vector2d(p(rng) / 3, p(rng) / 3), 5.0);
        ASSERT_TRUE(isSimplePolygon(poly));
        const std::vector<Vector2d> dense = sampleLoop(poly, 0.01);
        for (int k = 0; k < 100; ++k)
        {
            const Vector2d q(p(rng), p(rng));
            const double boundary = pointPolygonBoundaryDistance(q, poly);
            if (boundary < 1e-9)
                continue; // on the boundary the winding oracle is undefined
            const bool in = insideByWinding(q, poly);
            ASSERT_EQ(pointInPolygon(q, poly), in);
            ASSERT_EQ(pointPolygonDistance(q, poly), in ? 0.0 : boundary);
            // The boundary distance against dense boundary samples.
            double sampled = INFINITY;
            for (const Vector2d &s : dense)
                sampled = std::min(sampled, (s - q).norm());
            ASSERT_GE(sampled, boundary - 1e-9);
            ASSERT_LE(sampled, boundary + 0.01);
        }
    }
}

TEST(Geometry2D, PointInPolygonBoundaryAndVertexRays)
{
    const std::vector<Vector2d> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    EXPECT_TRUE(pointInPolygon({0, 1}, square)); // on an edge
    EXPECT_TRUE(pointInPolygon({2, 2}, square)); // on a vertex
    EXPECT_TRUE(pointInPolygon({1, 1}, square));
    EXPECT_FALSE(pointInPolygon({-1, 2}, square)); // the ray passes through a vertex
    EXPECT_FALSE(pointInPolygon({-1, 0}, square));
    // A non-convex "M": the ray from (0.5, 2) passes a reflex vertex.
    const std::vector<Vector2d> m{{0, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}};
    EXPECT_TRUE(pointInPolygon({1, 2}, m));
    EXPECT_FALSE(pointInPolygon({2, 3}, m));
    EXPECT_TRUE(pointInPolygon({3, 2}, m));
    EXPECT_FALSE(pointInPolygon({-1, 2}, m));
}

TEST(Geometry2D, SimplicityAgainstConvexPositionOracle)
{
    // Points in convex position form a simple polygon only in their cyclic angular order (either
    // direction, any rotation): an independent oracle for every permutation.
    std::mt19937_64 rng(103);
    std::uniform_real_distribution<double> u(0.0, 2 * M_PI);
    for (int c = 0; c < 300; ++c)
    {
        const int n = 4 + static_cast<int>(rng() % 4);
        std::vector<double> angles;
        for (int i = 0; i < n; ++i)
            angles.push_back(u(rng));
        std::sort(angles.begin(), angles.end());
        std::vector<int> order(static_cast<std::size_t>(n));
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        std::vector<Vector2d> poly;
        for (int i : order)
            poly.push_back(Vector2d(std::cos(angles[std::size_t(i)]), std::sin(angles[std::size_t(i)])) * 3.0);
        bool cyclic = true;
        const int dir = (order[1] - order[0] + n) % n == 1 ? 1 : n - 1;
        for (int i = 0; i < n; ++i)
            cyclic = cyclic && (order[std::size_t((i + 1) % n)] - order[std::size_t(i)] + n) % n == dir;
        ASSERT_EQ(isSimplePolygon(poly), cyclic);
    }
}

TEST(Geometry2D, SimplicityHandCases)
{
    EXPECT_TRUE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {1, 0}, {0, 1}}));
    EXPECT_FALSE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {1, 0}}));
    EXPECT_FALSE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {1, 0}, {2, 0}}));         // no area
    EXPECT_FALSE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {2, 0}, {2, 0}, {0, 2}})); // repeated vertex
    EXPECT_FALSE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {2, 0}, {1, 0}, {1, 2}})); // spike folds back
    EXPECT_FALSE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}})); // touches
    EXPECT_TRUE(isSimplePolygon(std::vector<Vector2d>{{0, 0}, {1, 0}, {2, 0}, {2, 2}})); // collinear vertex ok
    EXPECT_NEAR(polygonSignedArea2(std::vector<Vector2d>{{0, 0}, {2, 0}, {2, 3}, {0, 3}}), 12.0, 1e-12);
    EXPECT_NEAR(polygonSignedArea2(std::vector<Vector2d>{{0, 3}, {2, 3}, {2, 0}, {0, 0}}), -12.0, 1e-12);
}

TEST(Geometry2D, RectangleVsDiskAgainstSampling)
{
    std::mt19937_64 rng(104);
    std::uniform_real_distribution<double> size(0.3, 5.0), p(-4.0, 4.0);
    for (int c = 0; c < 150; ++c)
    {
        const Pose2 pose = randomPose(rng, 2.0);
        const double l = size(rng), w = size(rng), r = size(rng) / 2;
        const Vector2d centre(p(rng), p(rng));
        const RectangleCorners rect = orientedRectangle(pose, l, w);
        checkAgainstOracle(rectangleShape(pose, l, w, STEP), diskShape(centre, r, STEP),
                           rectangleIntersectsDisk(rect, centre, r), polygonDiskDistance(rect, centre, r), H, STEP,
                           "rect/disk case " + std::to_string(c));
    }
}

TEST(Geometry2D, RectangleVsNonConvexPolygonAgainstSampling)
{
    std::mt19937_64 rng(105);
    std::uniform_real_distribution<double> size(0.3, 5.0), p(-3.0, 3.0);
    for (int c = 0; c < 150; ++c)
    {
        const Pose2 pose = randomPose(rng, 2.0);
        const double l = size(rng), w = size(rng);
        const std::vector<Vector2d> poly = randomStarPolygon(rng, Vector2d(p(rng), p(rng)), 3.0);
        const RectangleCorners rect = orientedRectangle(pose, l, w);
        checkAgainstOracle(rectangleShape(pose, l, w, STEP), polygonShape(poly, STEP),
                           rectangleIntersectsPolygon(rect, poly), polygonPolygonDistance(rect, poly), H, STEP,
                           "rect/polygon case " + std::to_string(c));
    }
}

TEST(Geometry2D, RectangleVsRectangleAgainstSampling)
{
    std::mt19937_64 rng(106);
    std::uniform_real_distribution<double> size(0.3, 5.0);
    for (int c = 0; c < 150; ++c)
    {
        const Pose2 pa = randomPose(rng, 2.5), pb = randomPose(rng, 2.5);
        const double la = size(rng), wa = size(rng), lb = size(rng), wb = size(rng);
        const RectangleCorners a = orientedRectangle(pa, la, wa), b = orientedRectangle(pb, lb, wb);
        checkAgainstOracle(rectangleShape(pa, la, wa, STEP), rectangleShape(pb, lb, wb, STEP),
                           rectanglesIntersect(a, b), polygonPolygonDistance(a, b), H, STEP,
                           "rect/rect case " + std::to_string(c));
        // Symmetry.
        ASSERT_EQ(rectanglesIntersect(a, b), rectanglesIntersect(b, a));
        ASSERT_NEAR(polygonPolygonDistance(a, b), polygonPolygonDistance(b, a), 1e-12);
    }
}

TEST(Geometry2D, RectangleVsCellAgainstSampling)
{
    std::mt19937_64 rng(107);
    std::uniform_real_distribution<double> size(0.1, 3.0), p(-3.0, 3.0);
    for (int c = 0; c < 150; ++c)
    {
        const Pose2 pose = randomPose(rng, 2.0);
        const double l = size(rng) * 2, w = size(rng);
        const double x0 = p(rng), y0 = p(rng), side = size(rng);
        const RectangleCorners rect = orientedRectangle(pose, l, w);
        Shape cell = polygonShape({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}, STEP);
        cell.contains = [=](const Vector2d &q)
        { return q.x() >= x0 && q.x() <= x0 + side && q.y() >= y0 && q.y() <= y0 + side; };
        checkAgainstOracle(
            rectangleShape(pose, l, w, STEP), cell, rectangleIntersectsCell(rect, x0, y0, x0 + side, y0 + side),
            polygonBoxDistance(rect, x0, y0, x0 + side, y0 + side), H, STEP, "rect/cell case " + std::to_string(c));
    }
}

TEST(Geometry2D, ContainmentAndTouchingCount)
{
    const RectangleCorners big = orientedRectangle({0, 0, 0.3}, 10, 10);
    const RectangleCorners small = orientedRectangle({0.5, 0.2, 1.0}, 1, 0.5);
    EXPECT_TRUE(rectanglesIntersect(big, small)); // no edge crossing: containment
    EXPECT_TRUE(rectanglesIntersect(small, big));
    EXPECT_TRUE(rectangleIntersectsDisk(big, {0, 0}, 0.1));        // disk inside
    EXPECT_TRUE(rectangleIntersectsDisk(small, {0.5, 0.2}, 50.0)); // rectangle inside disk
    // Touching edges are a collision (closed sets), a hair apart is not.
    const RectangleCorners unit = orientedRectangle({0.5, 0.5, 0.0}, 1, 1);
    EXPECT_TRUE(rectangleIntersectsCell(unit, 1.0, 0.0, 2.0, 1.0));
    EXPECT_FALSE(rectangleIntersectsCell(unit, 1.0 + 1e-9, 0.0, 2.0, 1.0));
    EXPECT_NEAR(polygonBoxDistance(unit, 1.0 + 1e-3, 0.0, 2.0, 1.0), 1e-3, 1e-12);
    EXPECT_TRUE(rectangleIntersectsDisk(unit, {2.0, 0.5}, 1.0));
    EXPECT_DOUBLE_EQ(diskDiskDistance({0, 0}, 1.0, {3, 4}, 1.5), 2.5);
    EXPECT_EQ(diskDiskDistance({0, 0}, 1.0, {1, 0}, 0.5), 0.0);
}

TEST(Geometry2D, RectangleInsideBounds)
{
    const Bounds b{-10, -10, 40, 40};
    EXPECT_TRUE(rectangleInsideBounds(orientedRectangle({-8, 0, 0}, 4, 1.8), b)); // touches xmin
    EXPECT_FALSE(rectangleInsideBounds(orientedRectangle({-8.001, 0, 0}, 4, 1.8), b));
    // Rotated 45 deg: the half diagonal reaches further than the half length.
    const double reach = (std::sqrt(2.0) / 2) * (2.0 + 0.9);
    EXPECT_TRUE(rectangleInsideBounds(orientedRectangle({40 - reach - 1e-9, 0, M_PI / 4}, 4, 1.8), b));
    EXPECT_FALSE(rectangleInsideBounds(orientedRectangle({40 - reach + 1e-6, 0, M_PI / 4}, 4, 1.8), b));
}

namespace
{
    /** A scenario holding one of every static obstacle kind, including a random occupancy grid. */
    Scenario mixedWorld(std::mt19937_64 &rng)
    {
        Scenario s;
        s.staticObstacles.push_back(DiskObstacle{{4.0, 4.0}, 1.0});
        s.staticObstacles.push_back(PolygonObstacle{{{-6, -6}, {-2, -6}, {-2, -2}, {-4, -4.5}, {-6, -2}}});
        s.staticObstacles.push_back(PointsObstacle{0.1, {{5.0, -5.0}, {5.5, -4.0}, {6.0, -3.5}}});
        OccupancyGridObstacle g;
        g.resolution = 0.25;
        g.origin = {-8.0, 1.0};
        g.cols = 16;
        g.rows = 12;
        g.occupied.resize(static_cast<std::size_t>(g.cols * g.rows));
        for (auto &cell : g.occupied)
            cell = (rng() % 10) == 0 ? 1 : 0;
        s.staticObstacles.push_back(g);
        return s;
    }

    /** Brute-force oracle distance from a rectangle to every obstacle piece of the scenario. */
    double bruteForceClearance(const RectangleCorners &r, const Scenario &s)
    {
        double best = INFINITY;
        best = std::min(best, polygonDiskDistance(r, {4.0, 4.0}, 1.0));
        best = std::min(best, polygonPolygonDistance(r, std::get<PolygonObstacle>(s.staticObstacles[1]).vertices));
        for (const Vector2d &p : std::get<PointsObstacle>(s.staticObstacles[2]).points)
            best = std::min(best, polygonDiskDistance(r, p, 0.1));
        const auto &g = std::get<OccupancyGridObstacle>(s.staticObstacles[3]);
        for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
                if (g.isOccupied(col, row))
                {
                    const double x = g.origin.x() + col * g.resolution, y = g.origin.y() + row * g.resolution;
                    best = std::min(best, polygonBoxDistance(r, x, y, x + g.resolution, y + g.resolution));
                }
        return best;
    }
} // namespace

TEST(Geometry2D, StaticObstaclesOfAScenarioAgainstBruteForce)
{
    std::mt19937_64 rng(108);
    std::uniform_real_distribution<double> size(0.5, 4.0);
    int hits = 0;
    for (int world = 0; world < 10; ++world)
    {
        const Scenario s = mixedWorld(rng);
        for (int c = 0; c < 100; ++c)
        {
            const RectangleCorners r = orientedRectangle(randomPose(rng, 9.0), size(rng), size(rng));
            const double oracle = bruteForceClearance(r, s);
            const double clearance = rectangleStaticClearance(r, s);
            ASSERT_NEAR(clearance, oracle, 1e-12);
            ASSERT_EQ(rectangleHitsStaticObstacle(r, s), oracle == 0.0);
            // A cap bounds the answer and the search, never changes a nearer result.
            ASSERT_EQ(rectangleStaticClearance(r, s, 0.3), std::min(oracle, 0.3));
            hits += oracle == 0.0;
        }
    }
    EXPECT_GT(hits, 100); // both outcomes are exercised
    EXPECT_LT(hits, 900);
}

TEST(Geometry2D, GridCellBordersAndFarRectangles)
{
    Scenario s;
    OccupancyGridObstacle g;
    g.resolution = 1.0;
    g.cols = 3;
    g.rows = 3;
    g.occupied = {0, 0, 0, 0, 1, 0, 0, 0, 0}; // only the centre cell [1,2] x [1,2]
    s.staticObstacles.push_back(g);
    // Touching the occupied cell's border from the left: a collision.
    EXPECT_TRUE(rectangleHitsStaticObstacle(orientedRectangle({0.5, 1.5, 0}, 1.0, 0.5), s));
    EXPECT_FALSE(rectangleHitsStaticObstacle(orientedRectangle({0.5 - 1e-9, 1.5, 0}, 1.0, 0.5), s));
    EXPECT_NEAR(rectangleStaticClearance(orientedRectangle({0.25, 1.5, 0}, 1.0, 0.5), s), 0.25, 1e-12);
    // Far from the map: exact distance to the cell, no overflow.
    EXPECT_NEAR(rectangleStaticClearance(orientedRectangle({1.5, 101.5, 0}, 1.0, 1.0), s), 99.0, 1e-9);
    EXPECT_EQ(rectangleStaticClearance(orientedRectangle({1e15, -1e15, 0}, 1.0, 1.0), s, 5.0), 5.0);
    EXPECT_FALSE(rectangleHitsStaticObstacle(orientedRectangle({-1e300, 1e300, 0}, 1.0, 1.0), s));
    EXPECT_THROW(rectangleHitsStaticObstacle(orientedRectangle({std::nan(""), 0, 0}, 1.0, 1.0), s),
                 std::invalid_argument);
    // No obstacles at all: infinite clearance.
    EXPECT_TRUE(std::isinf(rectangleStaticClearance(orientedRectangle({0, 0, 0}, 1, 1), Scenario{})));
}
