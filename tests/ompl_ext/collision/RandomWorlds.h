#pragma once

// Seeded random worlds for the collision tests.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Scenario.h"
#include "lastmile/core/StaticObstacles.h"

namespace lastmile::test
{
    /** A star-shaped polygon with \e n vertices: simple, usually non-convex; clockwise when \e clockwise. */
    inline PolygonObstacle randomStarPolygon(std::mt19937 &rng, const Eigen::Vector2d &centre, double rmin, double rmax,
                                             int n, bool clockwise)
    {
        std::uniform_real_distribution<double> radius(rmin, rmax), jitter(0.1, 0.9);
        PolygonObstacle poly;
        for (int i = 0; i < n; ++i)
        {
            const double a = 2.0 * M_PI * (i + jitter(rng)) / n;
            const double r = radius(rng);
            poly.vertices.emplace_back(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a));
        }
        if (clockwise)
            std::reverse(poly.vertices.begin(), poly.vertices.end());
        return poly;
    }

    /** A grid with random rectangular blobs and single cells. */
    inline OccupancyGridObstacle randomGrid(std::mt19937 &rng, const Eigen::Vector2d &origin, int cols, int rows,
                                            double resolution, double density)
    {
        OccupancyGridObstacle g;
        g.origin = origin;
        g.cols = cols;
        g.rows = rows;
        g.resolution = resolution;
        g.occupied.assign(static_cast<std::size_t>(cols * rows), 0);
        std::uniform_int_distribution<int> col(0, cols - 1), row(0, rows - 1), size(1, 6);
        std::bernoulli_distribution single(density);
        for (int k = 0; k < 4; ++k)
        {
            const int c0 = col(rng), r0 = row(rng), w = size(rng), h = size(rng);
            for (int r = r0; r < std::min(rows, r0 + h); ++r)
                for (int c = c0; c < std::min(cols, c0 + w); ++c)
                    g.occupied[static_cast<std::size_t>(r * cols + c)] = 1;
        }
        for (auto &cell : g.occupied)
            if (single(rng))
                cell = 1;
        return g;
    }

    struct RandomWorld
    {
        Bounds bounds;
        std::vector<StaticObstacle> obstacles;
    };

    /** Disks, star polygons, point clouds and one small grid in a 30 m x 30 m world. */
    inline RandomWorld randomWorld(std::mt19937 &rng)
    {
        RandomWorld w;
        w.bounds = {0.0, 0.0, 30.0, 30.0};
        std::uniform_real_distribution<double> pos(2.0, 28.0), rad(0.3, 2.0);
        std::uniform_int_distribution<int> count(2, 5), vertices(3, 12);
        std::bernoulli_distribution coin(0.5);
        for (int i = count(rng); i > 0; --i)
            w.obstacles.push_back(DiskObstacle{Eigen::Vector2d(pos(rng), pos(rng)), rad(rng)});
        for (int i = count(rng); i > 0; --i)
            w.obstacles.push_back(
                randomStarPolygon(rng, Eigen::Vector2d(pos(rng), pos(rng)), 0.5, 3.0, vertices(rng), coin(rng)));
        PointsObstacle points;
        points.radius = coin(rng) ? 0.0 : 0.05;
        const Eigen::Vector2d cluster(pos(rng), pos(rng));
        std::normal_distribution<double> spread(0.0, 1.5);
        for (int i = 0; i < 20; ++i)
            points.points.emplace_back(cluster.x() + spread(rng), cluster.y() + spread(rng));
        w.obstacles.push_back(points);
        w.obstacles.push_back(randomGrid(rng, Eigen::Vector2d(pos(rng) - 2.0, pos(rng) - 2.0), 16, 16, 0.25, 0.05));
        return w;
    }
} // namespace lastmile::test
