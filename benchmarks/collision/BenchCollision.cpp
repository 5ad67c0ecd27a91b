// Cost of CollisionWorld queries in three worlds: the paper's 15 disks, a parking lot of polygons, a grid map.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <utility>
#include <variant>
#include <vector>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"

using namespace lastmile;

namespace
{
    void addPolygon(Scenario &s, std::vector<Eigen::Vector2d> vertices)
    {
        s.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>, PolygonObstacle{std::move(vertices)});
    }

    /** Rows of parked cars (rectangles) with L-shaped kerb islands between aisles, 60 m x 40 m. */
    Scenario parkingLot()
    {
        Scenario s;
        s.bounds = {0, 0, 60, 40};
        std::mt19937 rng(3);
        std::bernoulli_distribution parked(0.7);
        for (double y : {5.0, 15.0, 25.0, 35.0})
        {
            for (double x = 4.0; x < 56.0; x += 2.6)
                if (parked(rng))
                    addPolygon(s, {{x, y - 2.2}, {x + 1.9, y - 2.2}, {x + 1.9, y + 2.2}, {x, y + 2.2}});
            addPolygon(s, {{1, y - 0.5}, {3, y - 0.5}, {3, y + 1}, {2, y + 1}, {2, y}, {1, y}});
        }
        return s;
    }

    /** A 40 m x 40 m map at 0.1 m cells: walls, rooms and scattered clutter. */
    Scenario gridMap()
    {
        Scenario s;
        s.bounds = {0, 0, 40, 40};
        OccupancyGridObstacle g;
        g.resolution = 0.1;
        g.cols = g.rows = 400;
        g.occupied.assign(400 * 400, 0);
        auto fill = [&](int c0, int r0, int c1, int r1)
        {
            for (int r = r0; r < r1; ++r)
                for (int c = c0; c < c1; ++c)
                    g.occupied[static_cast<std::size_t>(r * 400 + c)] = 1;
        };
        fill(0, 0, 400, 3);
        fill(0, 397, 400, 400);
        for (int k = 1; k < 4; ++k)
        {
            fill(k * 100 - 2, 0, k * 100 + 2, 250);
            fill(k * 100 - 40, 300, k * 100 + 40, 304);
        }
        std::mt19937 rng(5);
        std::uniform_int_distribution<int> cell(5, 394);
        for (int k = 0; k < 600; ++k)
        {
            const int c = cell(rng), r = cell(rng);
            fill(c, r, c + 2, r + 3);
        }
        s.staticObstacles.push_back(g);
        return s;
    }

    std::vector<Pose2> poses(const Bounds &b, int n)
    {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> x(b.xmin, b.xmax), y(b.ymin, b.ymax), th(-M_PI, M_PI);
        std::vector<Pose2> out;
        for (int i = 0; i < n; ++i)
            out.push_back({x(rng), y(rng), th(rng)});
        return out;
    }

    Scenario world(int which)
    {
        if (which == 0)
            return makeDiskWorld(1);
        return which == 1 ? parkingLot() : gridMap();
    }

    const char *worldName(int which)
    {
        return which == 0 ? "disks15" : which == 1 ? "parking_lot" : "grid400";
    }

    void BM_IsValid(benchmark::State &state)
    {
        const Scenario s = world(static_cast<int>(state.range(0)));
        const CollisionWorld w(s);
        const auto ps = poses(s.bounds, 4096);
        std::size_t i = 0, valid = 0;
        for (auto _ : state)
            valid += w.isValid(ps[i++ & 4095]);
        benchmark::DoNotOptimize(valid);
        state.SetLabel(std::string(worldName(static_cast<int>(state.range(0)))) + ", " +
                       std::to_string(w.pieceCount()) + " FCL pieces");
    }
    BENCHMARK(BM_IsValid)->DenseRange(0, 2);

    void BM_Clearance(benchmark::State &state)
    {
        const Scenario s = world(static_cast<int>(state.range(0)));
        const CollisionWorld w(s);
        const auto ps = poses(s.bounds, 4096);
        std::size_t i = 0;
        double sum = 0.0;
        for (auto _ : state)
            sum += w.clearance(ps[i++ & 4095]);
        benchmark::DoNotOptimize(sum);
        state.SetLabel(worldName(static_cast<int>(state.range(0))));
    }
    BENCHMARK(BM_Clearance)->DenseRange(0, 2);

    /** A free 1 m arc of curvature 0.25 at the default margin (3 adaptive samples, each free at a 0.5 m inflation). */
    void BM_MotionPerMetre(benchmark::State &state)
    {
        const CollisionWorld w(Bounds{-50, -50, 50, 50}, {}, CircleFootprint(4.0, 1.8));
        const double k = 0.25;
        auto arc = [k](double s) { return Pose2{std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s}; };
        bool ok = true;
        for (auto _ : state)
            ok = ok && w.isMotionValid(arc, 1.0, k);
        benchmark::DoNotOptimize(ok);
    }
    BENCHMARK(BM_MotionPerMetre);

    void BM_Build(benchmark::State &state)
    {
        const Scenario s = world(static_cast<int>(state.range(0)));
        for (auto _ : state)
        {
            CollisionWorld w(s);
            benchmark::DoNotOptimize(w.pieceCount());
        }
        state.SetLabel(worldName(static_cast<int>(state.range(0))));
    }
    BENCHMARK(BM_Build)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
