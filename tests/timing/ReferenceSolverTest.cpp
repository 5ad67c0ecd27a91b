// The planner (layered search + Ceres) against reference solvers on small seeded instances:
// (1) dynamic programming over discretised (t_i, v_i) per node with its own constraint code,
// then a local polish; (2) brute-force enumeration of every interval sequence, each optimised.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "TimingTestSupport.h"
#include "TrajectoryJudge.h"
#include "lastmile/timing/LayeredIntervalSearch.h"
#include "lastmile/timing/TimingOptimizer.h"
#include "lastmile/timing/TimingPlanner.h"
#include "lastmile/timing/TimingVerifier.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    const double INF = std::numeric_limits<double>::infinity();

    /** Independent constraint code of the DP: one segment (ds, dt, v0, v1) inside the limits? */
    bool segmentOk(double ds, double dt, double v0, double v1, double vmax, double amax, double &accelCost)
    {
        if (!(dt > 0.0))
            return false;
        const double c = 3.0 * ds / dt - v0 - v1;
        if (c < 0.0 || c > vmax)
            return false;
        const double as = 2.0 * (c - v0) / dt, ae = 2.0 * (v1 - c) / dt;
        if (std::abs(as) > amax || std::abs(ae) > amax)
            return false;
        accelCost = 0.5 * (as * as + ae * ae);
        return true;
    }

    bool spanSafe(const IntervalList &list, double a, double b)
    {
        for (const TimeInterval &J : list)
            if (J.begin <= a && b <= J.end)
                return true;
        return false;
    }

    /** DP over t on a grid of step h and v on a grid of step dv; returns the cost (INF if none). */
    double dynamicProgramming(const TimingProblemData &d, double h, double dv, double horizon,
                              std::vector<double> &tOut, std::vector<double> &vOut)
    {
        const std::size_t n = d.nodeCount();
        const MotionLimits lim = d.limits.shrunk(1e-6);
        const int T = static_cast<int>(horizon / h) + 1, V = static_cast<int>(lim.maxSpeed / dv) + 1;
        const double wa = d.accelerationWeight();
        // value[i][ti * V + vi], parent index
        std::vector<std::vector<double>> value(n, std::vector<double>(static_cast<std::size_t>(T * V), INF));
        std::vector<std::vector<int>> parent(n, std::vector<int>(static_cast<std::size_t>(T * V), -1));
        auto tOf = [&](std::size_t i, int ti) { return i == 0 ? d.startTime : d.startTime + ti * h; };
        auto vOf = [&](std::size_t i, int vi) { return i == 0 ? d.startSpeed : vi * dv; };
        value[0][0] = 0.0; // the start state (t0, v0) is state 0 of layer 0
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            const bool last = i + 2 == n;
            for (int s = 0; s < T * V; ++s)
            {
                const double base = value[i][static_cast<std::size_t>(s)];
                if (base == INF)
                    continue;
                const double t0 = tOf(i, s / V), v0 = vOf(i, s % V);
                for (int ti = s / V + 1; ti < T; ++ti)
                {
                    const double t1 = tOf(i + 1, ti);
                    if (t1 <= t0 || !spanSafe(d.segmentSafe[i], t0, t1))
                        continue;
                    for (int vi = 0; vi < (last ? 1 : V); ++vi)
                    {
                        double acc = 0.0;
                        if (!segmentOk(d.segmentLengths[i], t1 - t0, v0, vi * dv, lim.maxSpeed, lim.maxAccel, acc))
                            continue;
                        const std::size_t key = static_cast<std::size_t>(ti * V + vi);
                        const double val = base + wa * acc;
                        if (val < value[i + 1][key])
                        {
                            value[i + 1][key] = val;
                            parent[i + 1][key] = s;
                        }
                    }
                }
            }
        }
        double best = INF;
        int bestState = -1;
        for (int ti = 0; ti < T; ++ti)
        {
            const double v = value[n - 1][static_cast<std::size_t>(ti * V)];
            const double T2 = tOf(n - 1, ti) - d.startTime;
            if (v < INF && v + d.timeWeight() * T2 * T2 < best)
            {
                best = v + d.timeWeight() * T2 * T2;
                bestState = ti * V;
            }
        }
        if (bestState < 0)
            return INF;
        tOut.assign(n, 0.0);
        vOut.assign(n, 0.0);
        int s = bestState;
        for (std::size_t i = n; i-- > 0;)
        {
            tOut[i] = tOf(i, s / V);
            vOut[i] = vOf(i, s % V);
            s = parent[i][static_cast<std::size_t>(s)];
        }
        return best;
    }

    std::vector<int> sequenceOf(const TimingProblemData &d, const std::vector<double> &t)
    {
        std::vector<int> seq;
        for (std::size_t i = 0; i + 1 < d.nodeCount(); ++i)
            for (std::size_t k = 0; k < d.segmentSafe[i].size(); ++k)
                if (d.segmentSafe[i][k].begin <= t[i] && t[i + 1] <= d.segmentSafe[i][k].end)
                {
                    seq.push_back(static_cast<int>(k));
                    break;
                }
        return seq;
    }

    /** Optimise a fixed sequence from a feasible start; INF when the result does not verify. */
    double polish(const TimingProblemData &d, const std::vector<int> &seq, const std::vector<double> &t,
                  const std::vector<double> &v)
    {
        const OptimizationOutcome o = TimingOptimizer().optimize(d, boundsForSequence(d, seq), t, v);
        if (!verifyTiming(d, o.t, o.v).ok)
            return INF;
        return timingCost(d, o.t, o.v);
    }

    /** Every interval sequence: a feasible start from the sequence-restricted search, then polish. */
    double bruteForceSequences(const TimingProblemData &d, int &feasibleSequences)
    {
        const std::size_t segs = d.nodeCount() - 1;
        std::vector<int> seq(segs, 0);
        double best = INF;
        feasibleSequences = 0;
        const LayeredIntervalSearch search;
        while (true)
        {
            const IntervalSearchResult r = search.search(d, &seq);
            if (r.found)
            {
                ++feasibleSequences;
                best = std::min({best, timingCost(d, r.t, r.v), polish(d, seq, r.t, r.v)});
            }
            std::size_t k = 0;
            while (k < segs && ++seq[k] >= static_cast<int>(d.segmentSafe[k].size()))
                seq[k++] = 0;
            if (k == segs)
                break;
        }
        return best;
    }
} // namespace

TEST(ReferenceSolvers, CeresMatchesDynamicProgrammingAndBruteForceOn200Instances)
{
    const VehicleParams car = testVehicle();
    TimingOptions options;
    options.horizon = 16.0;
    const TimingPlanner planner(car, options);
    std::vector<double> gaps, dpRawGaps;
    int instances = 0, worseSequence = 0, plannerMissed = 0, multiSequence = 0;
    int searchAboveBound = 0; // control: the search's own timing, before the optimiser
    double worstViolation = 0.0;
    for (unsigned seed = 0; seed < 2000 && instances < 200; ++seed)
    {
        std::mt19937 rng(20000 + seed);
        const GeometricPath path = randomPath(rng, 7 + static_cast<int>(seed % 2));
        ObstacleList obstacles;
        std::uniform_int_distribution<int> node(static_cast<int>(path.size()) - 4, static_cast<int>(path.size()) - 2),
            count(1, 2);
        std::uniform_real_distribution<double> tc(3.0, 8.0), speed(1.5, 3.0), r(0.2, 0.5);
        const int m = count(rng);
        for (int k = 0; k < m; ++k)
            obstacles.push_back(crossingObstacle(path, node(rng), tc(rng), speed(rng), ObstacleShape::disk(r(rng))));
        StartMotion start;
        start.speed = 0.5 * (seed % 3);

        TimingProblemData d;
        ASSERT_TRUE(planner.buildProblem(path, start, obstacles, {}, d).empty());
        if (d.startSpeed * d.startSpeed > 2.0 * d.limits.maxAccel * path.back().s)
            continue;
        std::vector<double> tDp, vDp;
        const double dpRaw = dynamicProgramming(d, 0.1, 0.25, 12.0, tDp, vDp);
        int feasibleSequences = 0;
        const double brute = bruteForceSequences(d, feasibleSequences);
        double reference = std::min(dpRaw, brute);
        if (dpRaw < INF)
        {
            ASSERT_TRUE(verifyTiming(d, tDp, vDp).ok) << "DP timing must verify: seed " << seed;
            reference = std::min(reference, polish(d, sequenceOf(d, tDp), tDp, vDp));
        }
        const TimingResult res = planner.plan(path, start, obstacles);
        if (reference == INF)
        {
            EXPECT_FALSE(res.ok()) << "planner found a timing no reference found: seed " << seed;
            continue;
        }
        if (!res.ok())
        {
            // The layered search is a heuristic: it could miss a sequence that exists. On these instances
            // it never does.
            ++plannerMissed;
            ADD_FAILURE() << "no safe timing, but a reference found one: seed " << seed << ": " << res.message;
            continue;
        }
        ++instances;
        multiSequence += feasibleSequences > 1 ? 1 : 0;
        lastmile::test::JudgeOptions chords; // the default geometry joins the nodes by chords
        chords.checkContinuity = false;
        EXPECT_EQ(lastmile::test::firstTrajectoryViolation(lastmile::test::scenarioForPath(path, car, start.speed),
                                                           res.trajectory, chords),
                  "")
            << "seed " << seed;
        const TimingCheck check = verifyTiming(d, res.timestamps, res.speeds);
        worstViolation = std::max(worstViolation, check.maxViolation);
        EXPECT_TRUE(check.ok) << check.reason;
        gaps.push_back((res.cost - reference) / reference);
        searchAboveBound += (res.searchCost - reference) / reference > 0.05 ? 1 : 0;
        if (gaps.back() > 0.01)
            std::printf("[reference] seed %u gap %.3f %% planner %.6f (search %.6f, %s) brute %.6f dp %.6f\n", seed,
                        100 * gaps.back(), res.cost, res.searchCost, res.message.c_str(), brute, dpRaw);
        if (dpRaw < INF)
            dpRawGaps.push_back((dpRaw - reference) / reference);
        if (brute < res.cost * (1.0 - 1e-3))
            ++worseSequence;
    }
    ASSERT_GE(instances, 200);
    std::sort(gaps.begin(), gaps.end());
    std::sort(dpRawGaps.begin(), dpRawGaps.end());
    const double median = gaps[gaps.size() / 2], worst = gaps.back();
    std::printf("[reference] instances %d (multi-sequence %d), planner missed %d, worse sequence than brute force %d\n",
                instances, multiSequence, plannerMissed, worseSequence);
    std::printf("[reference] cost gap to reference: median %.4f %%, max %.4f %%, min %.4f %%; raw DP gap median %.2f "
                "%%; worst violation %.3g\n",
                100 * median, 100 * worst, 100 * gaps.front(), 100 * dpRawGaps[dpRawGaps.size() / 2], worstViolation);
    RecordProperty("median_gap_percent", std::to_string(100 * median));
    RecordProperty("max_gap_percent", std::to_string(100 * worst));
    RecordProperty("worse_sequence", worseSequence);
    RecordProperty("planner_missed", plannerMissed);
    EXPECT_EQ(plannerMissed, 0);
    EXPECT_EQ(worseSequence, 0); // the brute force over sequences never beats the planner's choice by 0.1 %
    EXPECT_LE(median, 0.01);
    EXPECT_LE(worst, 0.05);
    EXPECT_LE(worstViolation, 1e-6);
    EXPECT_GT(multiSequence, 20); // the instances do exercise the interval choice
    // Control: a planner that returned the search's timing unoptimised would break the 5 % bound.
    EXPECT_GT(searchAboveBound, 0);
}
