#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/planner/PlanarGridNearestNeighbors.h"

using lastmile::PlanarGridNearestNeighbors;

namespace
{
    struct Point
    {
        double x, y;
        int id; ///< insertion number: the oracle's tie-break
    };
    using Grid = PlanarGridNearestNeighbors<const Point *>;

    Grid makeGrid(double cell)
    {
        return Grid(cell, [](const Point *const &p) { return std::make_pair(p->x, p->y); });
    }

    double distance(const Point &a, const Point &b)
    {
        const double dx = a.x - b.x, dy = a.y - b.y;
        return std::sqrt(dx * dx + dy * dy);
    }

    /** Brute-force oracle: every point, sorted by (distance, insertion number). */
    std::vector<const Point *> sortedByDistance(const std::vector<Point> &points, const Point &q)
    {
        std::vector<const Point *> all;
        for (const Point &p : points)
            all.push_back(&p);
        std::sort(all.begin(), all.end(),
                  [&](const Point *a, const Point *b)
                  {
                      const double da = distance(*a, q), db = distance(*b, q);
                      return da < db || (da == db && a->id < b->id);
                  });
        return all;
    }

    /** Clustered points (dense blobs, a sparse spread, exact duplicates) in a 60 m square. */
    std::vector<Point> randomPoints(std::mt19937_64 &rng, int n)
    {
        std::uniform_real_distribution<double> u(-30.0, 30.0);
        std::normal_distribution<double> blob(0.0, 0.7);
        std::vector<Point> points;
        points.reserve(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
        {
            Point p{u(rng), u(rng), i};
            if (i % 3 == 0)
                p = Point{5.0 + blob(rng), -4.0 + blob(rng), i};
            if (i % 17 == 5 && i > 0)
                p = Point{points[static_cast<std::size_t>(i / 2)].x, points[static_cast<std::size_t>(i / 2)].y, i};
            points.push_back(p);
        }
        return points;
    }
} // namespace

// Oracle: brute force over all points. Sizes from 1 to 3000 (the sparse scan-everything path and the ring
// search), queries inside, at and far outside the points, k from 1 to more than the size, radii from 0.
TEST(PlanarGridNearestNeighbors, AnswersAsBruteForceIncludingTies)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> far(-200.0, 200.0);
    for (const int n : {1, 2, 7, 60, 400, 3000})
        for (const double cell : {0.3, 1.0, 4.0})
        {
            const std::vector<Point> points = randomPoints(rng, n);
            Grid grid = makeGrid(cell);
            for (const Point &p : points)
                grid.add(&p);
            ASSERT_EQ(grid.size(), points.size());
            for (int q = 0; q < 40; ++q)
            {
                Point query{far(rng) * (q % 4 == 0 ? 1.0 : 0.15), far(rng) * (q % 4 == 0 ? 1.0 : 0.15), -1};
                if (q % 5 == 1)
                    query = points[static_cast<std::size_t>(q) % points.size()]; // on a point: distance 0
                const std::vector<const Point *> oracle = sortedByDistance(points, query);
                for (const std::size_t k : {std::size_t{1}, std::size_t{12}, std::size_t{16}, points.size() + 3})
                {
                    std::vector<const Point *> got;
                    grid.nearestK(&query, k, got);
                    const std::size_t expected = std::min(k, points.size());
                    ASSERT_EQ(got.size(), expected) << "n " << n << " cell " << cell << " k " << k;
                    for (std::size_t i = 0; i < expected; ++i)
                        ASSERT_EQ(got[i], oracle[i]) << "n " << n << " cell " << cell << " k " << k << " i " << i;
                }
                EXPECT_EQ(grid.nearest(&query), oracle.front());
                for (const double radius : {0.0, 0.5, 3.0, 8.0, 500.0})
                {
                    std::vector<const Point *> got;
                    grid.nearestR(&query, radius, got);
                    std::vector<const Point *> expected;
                    for (const Point *p : oracle)
                        if (distance(*p, query) <= radius)
                            expected.push_back(p);
                    ASSERT_EQ(got, expected) << "n " << n << " cell " << cell << " radius " << radius;
                    // The filtered query keeps the same order.
                    std::vector<const Point *> even, evenExpected;
                    grid.nearestR(&query, radius, even, [](const Point *p) { return p->id % 2 == 0; });
                    for (const Point *p : expected)
                        if (p->id % 2 == 0)
                            evenExpected.push_back(p);
                    ASSERT_EQ(even, evenExpected);
                }
            }
        }
}

// The ring search stops once k found points are nearer than the rings' box edge beyond which occupied
// cells remain: points on a lattice of the cells' own edges and queries on, and a hair off, those edges
// put candidates at exactly that distance (ties broken by insertion order), where stopping a ring early
// or late shows.
TEST(PlanarGridNearestNeighbors, AnswersAsBruteForceWithPointsAndQueriesOnCellEdges)
{
    std::mt19937_64 rng(23);
    std::uniform_int_distribution<int> lattice(-12, 12);
    std::uniform_int_distribution<int> pick(0, 4);
    const double nudges[] = {0.0, 1e-12, -1e-12, 0.5, 0.25};
    for (const double cell : {0.5, 1.0, 3.0})
    {
        std::vector<Point> points;
        for (int i = 0; i < 500; ++i)
            points.push_back(Point{cell * lattice(rng), cell * lattice(rng), i});
        Grid grid = makeGrid(cell);
        for (const Point &p : points)
            grid.add(&p);
        for (int q = 0; q < 300; ++q)
        {
            const Point query{cell * (lattice(rng) + nudges[pick(rng)]), cell * (lattice(rng) + nudges[pick(rng)]), -1};
            const std::vector<const Point *> oracle = sortedByDistance(points, query);
            for (const std::size_t k : {std::size_t{1}, std::size_t{4}, std::size_t{12}, std::size_t{40}})
            {
                std::vector<const Point *> got;
                grid.nearestK(&query, k, got);
                ASSERT_EQ(got.size(), k);
                for (std::size_t i = 0; i < k; ++i)
                    ASSERT_EQ(got[i], oracle[i])
                        << "cell " << cell << " query " << query.x << " " << query.y << " k " << k << " i " << i;
            }
        }
    }
}

TEST(PlanarGridNearestNeighbors, ListRemoveClearAndEmpty)
{
    std::mt19937_64 rng(3);
    const std::vector<Point> points = randomPoints(rng, 200);
    Grid grid = makeGrid(1.0);
    const Point origin{0.0, 0.0, -1};
    EXPECT_THROW(grid.nearest(&origin), ompl::Exception);
    std::vector<const Point *> out;
    grid.nearestK(&origin, 5, out);
    EXPECT_TRUE(out.empty());
    for (const Point &p : points)
        grid.add(&p);
    grid.list(out);
    ASSERT_EQ(out.size(), points.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_EQ(out[i], &points[i]) << "insertion order";
    // Remove every other point: queries answer as brute force over the rest.
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        if (i % 2 == 0)
        {
            EXPECT_TRUE(grid.remove(&points[i]));
        }
    }
    EXPECT_FALSE(grid.remove(&points[0]));
    EXPECT_EQ(grid.size(), points.size() / 2);
    std::vector<const Point *> all;
    grid.list(all);
    for (const Point *p : all)
        EXPECT_EQ(p->id % 2, 1);
    grid.nearestK(&origin, 10, out);
    ASSERT_EQ(out.size(), 10u);
    for (std::size_t i = 1; i < out.size(); ++i)
        EXPECT_LE(distance(*out[i - 1], origin), distance(*out[i], origin));
    for (const Point *p : all)
    {
        if (std::find(out.begin(), out.end(), p) == out.end())
        {
            EXPECT_GE(distance(*p, origin), distance(*out.back(), origin));
        }
    }
    grid.clear();
    EXPECT_EQ(grid.size(), 0u);
    EXPECT_THROW(Grid(0.0, [](const Point *const &p) { return std::make_pair(p->x, p->y); }), ompl::Exception);
}

// Oracle: brute force over the points added so far, after every add. The points spiral outwards, so the
// dense cell array is regrown again and again; one far point (10 km) makes the occupied box too large for
// it (hash-map lookups), and later removals empty cells of either kind. Broken variant this catches: a cell
// added or emptied without its dense entry updated (a query then misses or reads a stale cell).
TEST(PlanarGridNearestNeighbors, AnswersAsBruteForceWhileGrowing)
{
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> jitter(-0.4, 0.4), angle(0.0, 2.0 * M_PI);
    std::vector<Point> points;
    points.reserve(700);
    for (int i = 0; i < 700; ++i)
    {
        const double r = 0.1 * i, a = angle(rng);
        points.push_back(i == 400 ? Point{1e4, -1e4, i} : Point{r * std::cos(a) + jitter(rng), r * std::sin(a), i});
    }
    Grid grid = makeGrid(1.0);
    std::vector<Point> added;
    added.reserve(points.size());
    const auto expectBruteForce = [&](const Point &query, const std::vector<Point> &present)
    {
        const std::vector<const Point *> oracle = sortedByDistance(present, query);
        std::vector<const Point *> got;
        grid.nearestK(&query, 12, got);
        ASSERT_EQ(got.size(), std::min<std::size_t>(12, present.size()));
        for (std::size_t i = 0; i < got.size(); ++i)
            ASSERT_EQ(got[i]->id, oracle[i]->id) << "size " << present.size() << " i " << i;
        grid.nearestR(&query, 3.0, got);
        std::size_t within = 0;
        while (within < oracle.size() && distance(*oracle[within], query) <= 3.0)
            ++within;
        ASSERT_EQ(got.size(), within) << "size " << present.size();
    };
    for (const Point &p : points)
    {
        grid.add(&p);
        added.push_back(p);
        const Point query{jitter(rng) * 100.0, jitter(rng) * 100.0, -1};
        expectBruteForce(query, added);
        expectBruteForce(p, added);
    }
    // Remove the points of the first rings (their cells empty) and the far one; query the rest.
    std::vector<Point> rest;
    for (const Point &p : points)
    {
        if (p.id < 150 || p.id == 400)
        {
            ASSERT_TRUE(grid.remove(&p));
        }
        else
            rest.push_back(p);
    }
    for (int q = 0; q < 50; ++q)
        expectBruteForce(Point{jitter(rng) * 40.0, jitter(rng) * 40.0, -1}, rest);
}
