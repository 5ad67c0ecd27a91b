// Curve engine benchmarks. Run in Release:
//   bench_curves --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <unistd.h>

#include "lastmile/core/FileUtil.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"
#include "lastmile/ompl_ext/curves/CurveSolver.h"

namespace
{
    using namespace lastmile;

    VehicleParams defaultCar()
    {
        VehicleParams v; // 4 m x 1.8 m, kmax 0.25
        v.maxCurvatureRate = 0.15;
        return v;
    }

    const CurveLibrary &library()
    {
        static const CurveLibrary lib = CurveLibrary::generate(defaultCar());
        return lib;
    }

    /** A boundary-value problem: start curvature, end curvature, target pose in the start frame. */
    struct Target
    {
        double kappa0, kappaF, dx, dy, dtheta;
    };

    /**
     * Random targets inside the table's domain (fixed seed): a start level, a distance within half a
     * ring spacing of a ring, an azimuth in that level's and ring's span, an end level and an end
     * heading within the heading spread of the natural heading.
     */
    std::vector<Target> domainTargets(std::size_t n)
    {
        const CurveLibrary &lib = library();
        const CurveLibraryConfig &c = lib.config();
        std::mt19937 rng(2024);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double ringStep = c.radiusCount > 1 ? (c.maxRadius - c.minRadius) / (c.radiusCount - 1) : 0.0;
        std::vector<Target> out;
        out.reserve(n);
        while (out.size() < n)
        {
            const int k0 = static_cast<int>(rng() % c.curvatureLevelCount);
            const int kf = static_cast<int>(rng() % c.curvatureLevelCount);
            const int ring = static_cast<int>(rng() % c.radiusCount);
            const double r = std::clamp(lib.radius(ring) + (u(rng) - 0.5) * ringStep, c.minRadius, c.maxRadius);
            double lo, hi;
            lib.azimuthRange(k0, ring, lo, hi);
            const double beta = lo + (hi - lo) * u(rng);
            const double spread = c.headingSpread * r / c.maxRadius;
            const double dtheta =
                CurveLibrary::naturalHeading(lib.curvatureLevel(k0), lib.curvatureLevel(kf), r, beta) +
                spread * (2 * u(rng) - 1);
            out.push_back(
                {lib.curvatureLevel(k0), lib.curvatureLevel(kf), r * std::cos(beta), r * std::sin(beta), dtheta});
        }
        return out;
    }

    const std::vector<Target> &targets()
    {
        static const std::vector<Target> t = domainTargets(10000);
        return t;
    }

    void BM_CurveSolve(benchmark::State &state)
    {
        const CurveSolver solver;
        const auto &t = targets();
        std::size_t i = 0, converged = 0, solves = 0;
        for (auto _ : state)
        {
            const Target &x = t[i];
            const CurveSolverResult r = solver.solve(x.kappa0, x.kappaF, x.dx, x.dy, x.dtheta);
            benchmark::DoNotOptimize(r);
            converged += r.converged();
            ++solves;
            i = (i + 1) % t.size();
        }
        state.counters["success_pct"] = 100.0 * converged / std::max<std::size_t>(1, solves);
    }
    BENCHMARK(BM_CurveSolve);

    /** Solver success rate over all 10000 domain targets, as a counter (and printed once). */
    void BM_CurveSolveSuccessRate(benchmark::State &state)
    {
        const CurveSolver solver;
        double rate = 0, meanIterations = 0;
        for (auto _ : state)
        {
            std::size_t ok = 0, iterations = 0;
            for (const Target &x : targets())
            {
                const CurveSolverResult r = solver.solve(x.kappa0, x.kappaF, x.dx, x.dy, x.dtheta);
                ok += r.converged();
                iterations += static_cast<std::size_t>(r.iterations);
            }
            rate = 100.0 * ok / targets().size();
            meanIterations = static_cast<double>(iterations) / targets().size();
        }
        state.counters["success_pct"] = rate;
        state.counters["mean_iterations"] = meanIterations;
        static bool printed = false;
        if (!printed)
        {
            std::printf("curve solver success over %zu targets in the table's domain: %.3f %% (mean %.2f Newton "
                        "iterations)\n",
                        targets().size(), rate, meanIterations);
            printed = true;
        }
    }
    BENCHMARK(BM_CurveSolveSuccessRate)->Unit(benchmark::kMillisecond);

    /** OMPL distance on the same start/goal pairs (start at the origin, goal = the target pose). */
    template <class Space>
    void omplDistance(benchmark::State &state)
    {
        auto space = std::make_shared<Space>(1.0 / defaultCar().maxCurvature);
        const auto &t = targets();
        std::vector<ompl::base::State *> goals;
        for (const Target &x : t)
        {
            auto *s = space->allocState()->template as<ompl::base::SE2StateSpace::StateType>();
            s->setXY(x.dx, x.dy);
            s->setYaw(x.dtheta);
            goals.push_back(s);
        }
        auto *start = space->allocState()->template as<ompl::base::SE2StateSpace::StateType>();
        start->setXY(0, 0);
        start->setYaw(0);
        std::size_t i = 0;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(space->distance(start, goals[i]));
            i = (i + 1) % goals.size();
        }
        for (auto *g : goals)
            space->freeState(g);
        space->freeState(start);
    }
    void BM_OmplReedsSheppDistance(benchmark::State &state)
    {
        omplDistance<ompl::base::ReedsSheppStateSpace>(state);
    }
    void BM_OmplDubinsDistance(benchmark::State &state)
    {
        omplDistance<ompl::base::DubinsStateSpace>(state);
    }
    BENCHMARK(BM_OmplReedsSheppDistance);
    BENCHMARK(BM_OmplDubinsDistance);

    void BM_CurveEval(benchmark::State &state)
    {
        const auto &entries = library().entries();
        std::size_t i = 0;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(entries[i].curve().endPose());
            i = (i + 1) % entries.size();
        }
    }
    BENCHMARK(BM_CurveEval);

    void BM_CurveSample2cm(benchmark::State &state)
    {
        const auto &entries = library().entries();
        std::size_t i = 0;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(entries[i].curve().sample(0.02));
            i = (i + 1) % entries.size();
        }
    }
    BENCHMARK(BM_CurveSample2cm)->Unit(benchmark::kMicrosecond);

    void BM_TableGeneration(benchmark::State &state)
    {
        std::size_t entries = 0, bytes = 0;
        for (auto _ : state)
        {
            const CurveLibrary lib = CurveLibrary::generate(defaultCar());
            entries = lib.size();
            bytes = serializeCurveLibrary(lib).size();
        }
        state.counters["entries"] = static_cast<double>(entries);
        state.counters["file_bytes"] = static_cast<double>(bytes);
    }
    BENCHMARK(BM_TableGeneration)->Unit(benchmark::kMillisecond);

    void BM_TableLoad(benchmark::State &state)
    {
        const std::string path =
            (std::filesystem::temp_directory_path() / ("lastmile_bench_table_" + std::to_string(::getpid()) + ".bin"))
                .string();
        saveCurveLibrary(library(), path);
        const VehicleParams v = defaultCar();
        const CurveLibraryConfig c = CurveLibraryConfig::defaultsFor(v);
        for (auto _ : state)
            benchmark::DoNotOptimize(loadCurveLibrary(path, v, c));
        state.counters["file_bytes"] = static_cast<double>(std::filesystem::file_size(path));
        std::filesystem::remove(path);
    }
    BENCHMARK(BM_TableLoad)->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
