// Timing stages for n nodes x m obstacles, and NLopt SLSQP on the same problems and constraints.

#include <benchmark/benchmark.h>

#include <cmath>

#include "TimingTestSupport.h"
#include "lastmile/timing/LayeredIntervalSearch.h"
#include "lastmile/timing/ManeuverEnvelopePrediction.h"
#include "lastmile/timing/TimingOptimizer.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/TimingVerifier.h"

#ifdef LASTMILE_HAVE_NLOPT
#include <nlopt.hpp>
#endif

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    struct Instance
    {
        GeometricPath path;
        ObstacleList obstacles;
    };

    /** n nodes ~1.1 m apart, m obstacles crossing the second half of the path, seeded. */
    Instance makeInstance(int n, int m)
    {
        std::mt19937 rng(static_cast<unsigned>(7 * n + m));
        Instance in;
        in.path = randomPath(rng, n);
        std::uniform_int_distribution<int> node(n / 2, n - 2);
        std::uniform_real_distribution<double> speed(1.0, 2.5), r(0.3, 0.6);
        for (int k = 0; k < m; ++k)
        {
            const int at = node(rng);
            const double tc = 0.4 * in.path[static_cast<std::size_t>(at)].s + 2.0 + 3.0 * k;
            in.obstacles.push_back(crossingObstacle(in.path, at, tc, speed(rng), ObstacleShape::disk(r(rng))));
        }
        return in;
    }

    TimingPlanner makePlanner(SubproblemSolver solver = SubproblemSolver::Ceres)
    {
        TimingOptions o;
        o.horizon = 200.0;
        o.optimizer.solver = solver;
        return TimingPlanner(testVehicle(), o);
    }

    /** Every segment's safe intervals of \e in, as buildProblem() computes them. */
    void runSafeIntervals(benchmark::State &state, const Instance &in)
    {
        const TimingPlanner planner = makePlanner();
        const SafeIntervalCalculator calc = planner.safeIntervalCalculator(0.0);
        for (auto _ : state)
            benchmark::DoNotOptimize(calc.segmentSafeIntervals(in.path, {}, in.obstacles));
    }

    void BM_SafeIntervals(benchmark::State &state)
    {
        runSafeIntervals(state, makeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
    }

    /**
     * m tracked cars crossing the second half of an n-node path, as the replanning loop predicts them:
     * constant velocity with a growing uncertainty radius, grown by a car's manoeuvre envelope. Every
     * window of their pieces has a larger radius at its end than at its start, so safe intervals bisect.
     */
    Instance makeTrackedInstance(int n, int m)
    {
        std::mt19937 rng(static_cast<unsigned>(11 * n + m));
        Instance in;
        in.path = randomPath(rng, n);
        std::uniform_int_distribution<int> node(n / 2, n - 2);
        std::uniform_real_distribution<double> speed(1.0, 2.5);
        const ManeuverLimits car{0.6, 1.5, 1.0};
        for (int k = 0; k < m; ++k)
        {
            const Pose2 &q = in.path[static_cast<std::size_t>(node(rng))].pose;
            const double tc = 2.0 + 3.0 * k, v = speed(rng);
            const Eigen::Vector2d across(-std::sin(q.theta), std::cos(q.theta));
            const Pose2 start{q.x - across.x() * v * tc, q.y - across.y() * v * tc, std::atan2(across.y(), across.x())};
            const auto tracked = std::make_shared<ConstantVelocityPrediction>(ObstacleShape::box(4.0, 1.8), 0.0, start,
                                                                              v * across, 0.1, 0.05, 2.0);
            in.obstacles.push_back(std::make_shared<ManeuverEnvelopePrediction>(tracked, 0.0, car));
        }
        return in;
    }

    void BM_SafeIntervalsTracked(benchmark::State &state)
    {
        runSafeIntervals(state,
                         makeTrackedInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
    }

    void BM_IntervalSearch(benchmark::State &state)
    {
        const Instance in = makeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
        TimingProblemData d;
        makePlanner().buildProblem(in.path, {}, in.obstacles, {}, d);
        const LayeredIntervalSearch search;
        for (auto _ : state)
            benchmark::DoNotOptimize(search.search(d));
    }

    /** The full timing: safe intervals, search, optimiser, verification, dense trajectory. */
    void runFullTiming(benchmark::State &state, SubproblemSolver solver)
    {
        const Instance in = makeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
        const TimingPlanner planner = makePlanner(solver);
        TimingResult res;
        for (auto _ : state)
            benchmark::DoNotOptimize(res = planner.plan(in.path, {}, in.obstacles));
        state.counters["cost"] = res.cost;
        state.counters["optimal"] = res.status == TimingStatus::Optimal ? 1.0 : 0.0;
        state.counters["tn_over_tmin"] = res.ok() ? res.timestamps.back() / res.minimumTime : 0.0;
    }

    /** plan() with its defaults (Ceres). */
    void BM_TimingOptimize(benchmark::State &state)
    {
        runFullTiming(state, SubproblemSolver::Ceres);
    }

    /** plan() with the opt-in banded Levenberg-Marquardt (SubproblemSolver::ChainLevenbergMarquardt). */
    void BM_TimingOptimizeChain(benchmark::State &state)
    {
        runFullTiming(state, SubproblemSolver::ChainLevenbergMarquardt);
    }

    /** Only the optimiser stage, from the search's timing (what SLSQP below is compared with). */
    void runOptimizerStage(benchmark::State &state, SubproblemSolver solver)
    {
        const Instance in = makeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
        TimingProblemData d;
        makePlanner().buildProblem(in.path, {}, in.obstacles, {}, d);
        const IntervalSearchResult s = LayeredIntervalSearch().search(d);
        const NodeTimeBounds b = boundsForSequence(d, s.sequence);
        TimingOptimizerOptions options;
        options.solver = solver;
        OptimizationOutcome o;
        for (auto _ : state)
            benchmark::DoNotOptimize(o = TimingOptimizer(options).optimize(d, b, s.t, s.v));
        state.counters["cost"] = o.cost;
        state.counters["verified"] = verifyTiming(d, o.t, o.v).ok ? 1.0 : 0.0;
        state.counters["outer"] = o.outerIterations;
        state.counters["inner"] = o.ceresIterations;
    }

    /** The optimiser as plan() runs it by default: ceres::Solve for every subproblem. */
    void BM_CeresStage(benchmark::State &state)
    {
        runOptimizerStage(state, SubproblemSolver::Ceres);
    }

    /** The same augmented-Lagrangian loop with the opt-in banded Levenberg-Marquardt. */
    void BM_ChainStage(benchmark::State &state)
    {
        runOptimizerStage(state, SubproblemSolver::ChainLevenbergMarquardt);
    }

#ifdef LASTMILE_HAVE_NLOPT
    /** SLSQP on x = (t_1..t_{n-1}, v_1..v_{n-2}): same objective, same constraints, same start. */
    struct SlsqpProblem
    {
        const TimingProblemData *d;
        MotionLimits lim;
        std::size_t n;

        void unpack(const double *x, std::vector<double> &t, std::vector<double> &v) const
        {
            t.assign(n, d->startTime);
            v.assign(n, 0.0);
            v[0] = d->startSpeed;
            for (std::size_t i = 1; i < n; ++i)
                t[i] = x[i - 1];
            for (std::size_t i = 1; i + 1 < n; ++i)
                v[i] = x[n - 1 + i - 1];
        }
        // Index of t_i / v_i in x, or -1 when fixed.
        int ti(std::size_t i) const { return i == 0 ? -1 : static_cast<int>(i - 1); }
        int vi(std::size_t i) const { return (i == 0 || i + 1 == n) ? -1 : static_cast<int>(n - 1 + i - 1); }
    };

    double slsqpObjective(unsigned dim, const double *x, double *grad, void *data)
    {
        const SlsqpProblem &p = *static_cast<SlsqpProblem *>(data);
        std::vector<double> t, v;
        p.unpack(x, t, v);
        if (grad)
            std::fill(grad, grad + dim, 0.0);
        const double wt = p.d->timeWeight(), wa = p.d->accelerationWeight();
        const double T = t[p.n - 1] - p.d->startTime;
        double f = wt * T * T;
        if (grad)
            grad[p.ti(p.n - 1)] += 2.0 * wt * T;
        for (std::size_t i = 0; i + 1 < p.n; ++i)
        {
            const double ds = p.d->segmentLengths[i], dt = t[i + 1] - t[i];
            const double c = 3.0 * ds / dt - v[i] - v[i + 1];
            const double as = 2.0 * (c - v[i]) / dt, ae = 2.0 * (v[i + 1] - c) / dt;
            f += wa * 0.5 * (as * as + ae * ae);
            if (!grad)
                continue;
            // d/d(t_i+1) = -d/d(t_i); dc/d(dt) = -3 ds / dt^2
            const double dcdt = -3.0 * ds / (dt * dt);
            const double dAs_ddt = 2.0 * dcdt / dt - as / dt, dAe_ddt = -2.0 * dcdt / dt - ae / dt;
            const double dAs_dv0 = 2.0 * (-1.0 - 1.0) / dt, dAs_dv1 = 2.0 * (-1.0) / dt;
            const double dAe_dv0 = -2.0 * (-1.0) / dt, dAe_dv1 = 2.0 * (1.0 + 1.0) / dt;
            const double g_ddt = wa * (as * dAs_ddt + ae * dAe_ddt);
            if (p.ti(i + 1) >= 0)
                grad[p.ti(i + 1)] += g_ddt;
            if (p.ti(i) >= 0)
                grad[p.ti(i)] -= g_ddt;
            if (p.vi(i) >= 0)
                grad[p.vi(i)] += wa * (as * dAs_dv0 + ae * dAe_dv0);
            if (p.vi(i + 1) >= 0)
                grad[p.vi(i + 1)] += wa * (as * dAs_dv1 + ae * dAe_dv1);
        }
        return f;
    }

    void slsqpConstraints(unsigned m, double *result, unsigned dim, const double *x, double *grad, void *data)
    {
        const SlsqpProblem &p = *static_cast<SlsqpProblem *>(data);
        std::vector<double> t, v;
        p.unpack(x, t, v);
        if (grad)
            std::fill(grad, grad + m * dim, 0.0);
        const double vmax = p.lim.maxSpeed, amax = p.lim.maxAccel;
        for (std::size_t i = 0; i + 1 < p.n; ++i)
        {
            const double ds = p.d->segmentLengths[i], dt = t[i + 1] - t[i];
            const double c = 3.0 * ds / dt - v[i] - v[i + 1];
            const double as = 2.0 * (c - v[i]) / dt, ae = 2.0 * (v[i + 1] - c) / dt;
            double *r = result + 6 * i;
            r[0] = -c / vmax;
            r[1] = (c - vmax) / vmax;
            r[2] = as / amax - 1.0;
            r[3] = -as / amax - 1.0;
            r[4] = ae / amax - 1.0;
            r[5] = -ae / amax - 1.0;
            if (!grad)
                continue;
            const double dcdt = -3.0 * ds / (dt * dt);
            // Partial derivatives of (c, as, ae) w.r.t. (dt, v0, v1).
            const double d_c[3] = {dcdt, -1.0, -1.0};
            const double d_as[3] = {2.0 * dcdt / dt - as / dt, -4.0 / dt, -2.0 / dt};
            const double d_ae[3] = {-2.0 * dcdt / dt - ae / dt, 2.0 / dt, 4.0 / dt};
            const double rows[6][3] = {
                {-d_c[0] / vmax, -d_c[1] / vmax, -d_c[2] / vmax}, {d_c[0] / vmax, d_c[1] / vmax, d_c[2] / vmax},
                {d_as[0] / amax, d_as[1] / amax, d_as[2] / amax}, {-d_as[0] / amax, -d_as[1] / amax, -d_as[2] / amax},
                {d_ae[0] / amax, d_ae[1] / amax, d_ae[2] / amax}, {-d_ae[0] / amax, -d_ae[1] / amax, -d_ae[2] / amax}};
            for (int k = 0; k < 6; ++k)
            {
                double *g = grad + (6 * i + static_cast<std::size_t>(k)) * dim;
                if (p.ti(i + 1) >= 0)
                    g[p.ti(i + 1)] += rows[k][0];
                if (p.ti(i) >= 0)
                    g[p.ti(i)] -= rows[k][0];
                if (p.vi(i) >= 0)
                    g[p.vi(i)] += rows[k][1];
                if (p.vi(i + 1) >= 0)
                    g[p.vi(i + 1)] += rows[k][2];
            }
        }
    }

    void BM_SlsqpStage(benchmark::State &state)
    {
        const Instance in = makeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
        TimingProblemData d;
        makePlanner().buildProblem(in.path, {}, in.obstacles, {}, d);
        const IntervalSearchResult s = LayeredIntervalSearch().search(d);
        const NodeTimeBounds b = boundsForSequence(d, s.sequence);
        SlsqpProblem p{&d, d.limits.shrunk(1e-6), d.nodeCount()};
        const std::size_t n = p.n, dim = 2 * n - 3;
        std::vector<double> lo(dim), hi(dim), x0(dim);
        for (std::size_t i = 1; i < n; ++i)
        {
            lo[i - 1] = b.lower[i];
            hi[i - 1] = b.upper[i];
            x0[i - 1] = s.t[i];
        }
        for (std::size_t i = 1; i + 1 < n; ++i)
        {
            lo[n - 2 + i] = 0.0;
            hi[n - 2 + i] = p.lim.maxSpeed;
            x0[n - 2 + i] = s.v[i];
        }
        double cost = 0.0;
        bool verified = false;
        for (auto _ : state)
        {
            nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(dim));
            opt.set_lower_bounds(lo);
            opt.set_upper_bounds(hi);
            opt.set_min_objective(slsqpObjective, &p);
            opt.add_inequality_mconstraint(slsqpConstraints, &p, std::vector<double>(6 * (n - 1), 1e-9));
            opt.set_ftol_rel(1e-10);
            opt.set_maxeval(2000);
            std::vector<double> x = x0;
            double f = 0.0;
            try
            {
                opt.optimize(x, f);
            }
            catch (const std::exception &)
            {
            }
            std::vector<double> t, v;
            p.unpack(x.data(), t, v);
            verified = verifyTiming(d, t, v).ok;
            cost = verified ? timingCost(d, t, v) : timingCost(d, s.t, s.v);
        }
        state.counters["cost"] = cost;
        state.counters["verified"] = verified ? 1.0 : 0.0;
    }
#endif

    void sizes(benchmark::internal::Benchmark *b)
    {
        for (int n : {20, 50, 100, 200})
            for (int m : {1, 5, 10})
                b->Args({n, m});
        b->Unit(benchmark::kMicrosecond);
    }

    /**
     * plan() on 50 nodes ~1.1 m apart with 5 crossing disks as in makeInstance(), with the middle 16
     * segments driven backwards (2 cusps, reverse speed 1.5 m/s) or, with range(0) = 0, forward: the cost
     * of reversing (the stretch-by-stretch start and the per-direction limits).
     */
    void BM_ReversingTiming(benchmark::State &state)
    {
        const int cusps = static_cast<int>(state.range(0)), n = 50;
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> len(0.8, 1.4), turn(-0.15, 0.15);
        GeometricPath path(1);
        for (int i = 1; i < n; ++i)
        {
            PathNode &from = path.back();
            from.reverse = cusps > 0 && i > 17 && i <= 33;
            const double ds = len(rng), dth = turn(rng), d = from.reverse ? -1.0 : 1.0;
            const double mid = from.pose.theta + 0.5 * dth;
            PathNode next;
            next.pose = {from.pose.x + d * ds * std::cos(mid), from.pose.y + d * ds * std::sin(mid),
                         from.pose.theta + dth};
            next.s = from.s + ds;
            next.kappa = d * dth / ds;
            path.push_back(next);
        }
        ObstacleList obstacles;
        std::uniform_int_distribution<int> node(n / 2, n - 2);
        std::uniform_real_distribution<double> speed(1.0, 2.5), r(0.3, 0.6);
        for (int k = 0; k < 5; ++k)
        {
            const int at = node(rng);
            const double tc = 0.4 * path[static_cast<std::size_t>(at)].s + 2.0 + 3.0 * k;
            obstacles.push_back(crossingObstacle(path, at, tc, speed(rng), ObstacleShape::disk(r(rng))));
        }
        VehicleParams car = testVehicle();
        car.maxReverseSpeed = 1.5;
        TimingOptions o;
        o.horizon = 200.0;
        const TimingPlanner planner(car, o);
        TimingResult res;
        for (auto _ : state)
        {
            res = planner.plan(path, {}, obstacles);
            benchmark::DoNotOptimize(res.timestamps.data());
        }
        state.counters["ok"] = res.ok() ? 1.0 : 0.0;
        state.counters["arrival"] = res.ok() ? res.timestamps.back() : 0.0;
        state.counters["t_min"] = res.minimumTime;
    }
} // namespace

BENCHMARK(BM_SafeIntervals)->Apply(sizes);
BENCHMARK(BM_SafeIntervalsTracked)->Apply(sizes);
BENCHMARK(BM_IntervalSearch)->Apply(sizes);
BENCHMARK(BM_TimingOptimize)->Apply(sizes);
BENCHMARK(BM_TimingOptimizeChain)->Apply(sizes);
// The target case on its own: the whole plan() for n = 50 nodes and 5 obstacles (target <= 2 ms),
// with the default (Ceres) and with the opt-in chain solver.
BENCHMARK(BM_TimingOptimize)->Name("BM_FullTiming_n50_m5")->Args({50, 5})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TimingOptimizeChain)->Name("BM_FullTiming_n50_m5_chain")->Args({50, 5})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReversingTiming)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CeresStage)->Apply(sizes);
BENCHMARK(BM_ChainStage)->Apply(sizes);
#ifdef LASTMILE_HAVE_NLOPT
BENCHMARK(BM_SlsqpStage)->Apply(sizes);
#endif
BENCHMARK_MAIN();
