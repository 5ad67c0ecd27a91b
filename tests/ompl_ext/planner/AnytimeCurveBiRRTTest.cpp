// CurveBiRRT's anytime mode (improvement_time > 0) on iteration-bounded, seeded disk-world problems:
// deterministic runs, no wall-clock figures. The first solution of the same seed is the oracle the
// anytime result is compared with (it is the first candidate route, so the result is never longer);
// the paths are checked by the independent test::firstPathViolation() and PathGeometric::check().
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include "../../support/PathChecks.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/CurveBiRRTSampler.h"
#include "lastmile/ompl_ext/planner/EllipseSampler.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    /** Iterations of every bounded solve (the first solution takes a few hundred on these worlds). */
    constexpr unsigned long ITERATIONS = 3000;

    struct AnytimeRun
    {
        bool solved{false};
        std::vector<CurveSegment> segments;
        std::vector<double> reportedCosts; ///< the intermediate solution callback's costs, in order
        unsigned long iterations{0};
        unsigned long routes{0};
        std::size_t pdefSolutions{0};
        double pdefBestLength{0.0};
        bool pathChecks{false};
        double bestCost{0.0};
    };

    /**
     * One solve of world \e world with planner seed \e seed, at most \e iterations iterations; anytime
     * without a time limit when \e anytime; \e threshold: the path length objective's cost threshold
     * (none: the planner's default objective).
     */
    AnytimeRun solveWorld(unsigned world, unsigned seed, bool anytime, unsigned long iterations = ITERATIONS,
                          double threshold = std::numeric_limits<double>::quiet_NaN())
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        const auto ss = makeScenarioSetup(makeDiskWorld(world));
        const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(seed);
        if (anytime)
            planner->setImprovementTime(std::numeric_limits<double>::infinity());
        if (!std::isnan(threshold))
        {
            auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(ss->getSpaceInformation());
            objective->setCostThreshold(ob::Cost(threshold));
            ss->setOptimizationObjective(objective);
        }
        AnytimeRun run;
        ss->setup();
        ss->getProblemDefinition()->setIntermediateSolutionCallback(
            [&run](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost cost)
            { run.reportedCosts.push_back(cost.value()); });
        run.solved =
            ss->solve(ob::PlannerTerminationCondition([&] { return planner->iterationCount() >= iterations; })) ==
            ob::PlannerStatus::EXACT_SOLUTION;
        run.segments = planner->solutionSegments();
        run.iterations = planner->iterationCount();
        run.routes = planner->routeCount();
        run.bestCost = planner->bestCost();
        run.pdefSolutions = ss->getProblemDefinition()->getSolutionCount();
        if (run.solved)
        {
            ompl::geometric::PathGeometric path = ss->getSolutionPath();
            run.pdefBestLength = path.length();
            run.pathChecks = path.check();
        }
        return run;
    }

    /** Bit for bit: every start node and curve coefficient equal. */
    bool sameSegments(const std::vector<CurveSegment> &a, const std::vector<CurveSegment> &b)
    {
        if (a.size() != b.size())
            return false;
        for (std::size_t i = 0; i < a.size(); ++i)
        {
            const PathNode &p = a[i].start, &q = b[i].start;
            const CubicCurvatureCurve &c = a[i].curve, &d = b[i].curve;
            if (p.pose.x != q.pose.x || p.pose.y != q.pose.y || p.pose.theta != q.pose.theta || p.kappa != q.kappa ||
                p.s != q.s || c.kappa0() != d.kappa0() || c.a() != d.a() || c.b() != d.b() || c.c() != d.c() ||
                c.length() != d.length())
                return false;
        }
        return true;
    }

    /** Disk worlds 1-20, planner seed = world: each is solved within ITERATIONS (both modes). */
    std::vector<unsigned> solvedWorlds()
    {
        std::vector<unsigned> worlds;
        for (unsigned w = 1; w <= 20; ++w)
            worlds.push_back(w);
        return worlds;
    }
} // namespace

// The first solution is the first candidate route, so the best one is never longer. Measured (3000
// iterations, seed = world): shorter on all 20 worlds (by 0.3-32 %).
TEST(AnytimeCurveBiRRT, NeverLongerThanTheFirstSolution)
{
    for (const unsigned world : solvedWorlds())
    {
        const AnytimeRun first = solveWorld(world, world, false);
        const AnytimeRun best = solveWorld(world, world, true);
        ASSERT_TRUE(first.solved && best.solved) << world;
        ASSERT_FALSE(best.reportedCosts.empty()) << world;
        // The anytime run finds the same first route (same seed, same iterations up to it).
        EXPECT_EQ(best.reportedCosts.front(), totalLength(first.segments)) << world;
        EXPECT_LE(totalLength(best.segments), totalLength(first.segments)) << world;
        EXPECT_GT(best.routes, 1u) << world; // it did keep going
    }
}

// Worlds whose first solution is a long loop. Measured (3000 iterations, seed = world), first -> anytime,
// for every world of 1-60 whose first solution is longer than 60 m: world 59 87.78 -> 38.52 m (-56.1 %),
// 45 62.79 -> 49.42 (-21.3 %); 36 113.97 -> 103.49 (-9.2 %, its first solution comes at iteration 1150) and
// 49 87.05 -> 84.40 (-3.0 %, at iteration 2073) are not listed. Asserted: world 59 at least 45 % shorter,
// world 45 at least 15 %.
TEST(AnytimeCurveBiRRT, LongLoopsBecomeShorterRoutes)
{
    for (const auto &[world, maxRatio] : {std::pair{59u, 0.55}, {45u, 0.85}})
    {
        const AnytimeRun first = solveWorld(world, world, false);
        const AnytimeRun best = solveWorld(world, world, true);
        ASSERT_TRUE(first.solved && best.solved) << world;
        EXPECT_GT(totalLength(first.segments), 60.0) << world; // a long loop: the case this test is about
        EXPECT_LE(totalLength(best.segments), maxRatio * totalLength(first.segments)) << world;
    }
}

TEST(AnytimeCurveBiRRT, BestRouteIsValidAndCurvatureContinuous)
{
    for (const unsigned world : solvedWorlds())
    {
        const AnytimeRun best = solveWorld(world, world, true);
        ASSERT_TRUE(best.solved) << world;
        EXPECT_TRUE(best.pathChecks) << world;
        // Dense exact car rectangle, curvature and its rate, and continuous junctions (pose and kappa).
        EXPECT_EQ(test::firstPathViolation(makeDiskWorld(world), best.segments), "") << world;
    }
}

// Each improvement goes to the ProblemDefinition and its callback, cheaper than the one before; the
// ProblemDefinition's best path is the planner's solution.
TEST(AnytimeCurveBiRRT, ImprovementsAreReportedInDecreasingCost)
{
    std::size_t improvements = 0;
    for (const unsigned world : solvedWorlds())
    {
        const AnytimeRun best = solveWorld(world, world, true);
        ASSERT_TRUE(best.solved) << world;
        for (std::size_t i = 1; i < best.reportedCosts.size(); ++i)
            EXPECT_LT(best.reportedCosts[i], best.reportedCosts[i - 1]) << world << " " << i;
        EXPECT_EQ(best.pdefSolutions, best.reportedCosts.size()) << world;
        EXPECT_EQ(best.reportedCosts.back(), best.bestCost) << world;
        EXPECT_EQ(best.bestCost, totalLength(best.segments)) << world;
        EXPECT_NEAR(best.pdefBestLength, best.bestCost, 1e-6) << world; // distance() is the arc length
        EXPECT_LE(best.pdefSolutions, best.routes) << world;
        improvements += best.reportedCosts.size() - 1;
    }
    EXPECT_GT(improvements, 0u); // the order was checked on something
}

// Control: a threshold the first solution satisfies stops the solve right after it, with the first
// solution's route and iteration count; without one (threshold 0) the same seed keeps going.
TEST(AnytimeCurveBiRRT, SatisfiedObjectiveStopsAtTheFirstSolution)
{
    for (const unsigned world : {1u, 3u, 15u})
    {
        const AnytimeRun first = solveWorld(world, world, false);
        const AnytimeRun satisfied = solveWorld(world, world, true, ITERATIONS, 1e9);
        ASSERT_TRUE(first.solved && satisfied.solved) << world;
        EXPECT_EQ(satisfied.iterations, first.iterations) << world;
        EXPECT_EQ(satisfied.routes, 1u) << world;
        EXPECT_TRUE(sameSegments(satisfied.segments, first.segments)) << world;
        const AnytimeRun never = solveWorld(world, world, true, ITERATIONS, 0.0);
        EXPECT_EQ(never.iterations, ITERATIONS) << world;
        EXPECT_GT(never.routes, 1u) << world;
    }
}

// A threshold between the first and the final cost: the solve stops at the first route below it
// (world 59, whose first solution is a long loop: 87.8 m, 38.5 m after ITERATIONS).
TEST(AnytimeCurveBiRRT, StopsAtTheFirstRouteBelowTheThreshold)
{
    const AnytimeRun first = solveWorld(59, 59, false);
    const double threshold = 0.9 * totalLength(first.segments);
    const AnytimeRun run = solveWorld(59, 59, true, ITERATIONS, threshold);
    ASSERT_TRUE(run.solved);
    EXPECT_LT(run.bestCost, threshold);
    EXPECT_LT(run.iterations, ITERATIONS);
    for (std::size_t i = 0; i + 1 < run.reportedCosts.size(); ++i)
        EXPECT_GE(run.reportedCosts[i], threshold) << i;
}

// Off (the default): one route, the first, reported once; bit for bit the route of an anytime run
// stopped at its first solution. Control: an anytime run that goes on ends at another route.
TEST(AnytimeCurveBiRRT, OffByDefaultStopsAtTheFirstSolution)
{
    const auto ss = makeScenarioSetup(makeDiskWorld(1));
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    EXPECT_EQ(planner->getImprovementTime(), 0.0);
    EXPECT_FALSE(planner->isAnytime());
    EXPECT_FALSE(planner->getSpecs().optimizingPaths);
    EXPECT_EQ(planner->params().getParams().at("improvement_time")->getValue(), "0");
    for (const unsigned world : {1u, 15u, 17u})
    {
        const AnytimeRun off = solveWorld(world, world, false);
        const AnytimeRun on = solveWorld(world, world, true, ITERATIONS, 1e9);
        ASSERT_TRUE(off.solved) << world;
        EXPECT_EQ(off.routes, 1u) << world;
        EXPECT_EQ(off.reportedCosts.size(), 1u) << world;
        EXPECT_LT(off.iterations, ITERATIONS) << world;
        EXPECT_TRUE(sameSegments(off.segments, on.segments)) << world;
        EXPECT_FALSE(sameSegments(off.segments, solveWorld(world, world, true).segments)) << world;
    }
}

TEST(AnytimeCurveBiRRT, ImprovementTimeIsValidated)
{
    const auto ss = makeScenarioSetup(makeDiskWorld(1));
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    EXPECT_THROW(planner->setImprovementTime(-0.1), std::invalid_argument);
    EXPECT_THROW(planner->setImprovementTime(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    EXPECT_TRUE(planner->params().setParam("improvement_time", "0.05"));
    EXPECT_EQ(planner->getImprovementTime(), 0.05);
    EXPECT_TRUE(planner->isAnytime());
    EXPECT_TRUE(planner->getSpecs().optimizingPaths);
    EXPECT_THROW(planner->setImprovementTime(1e10), std::invalid_argument);
    planner->setImprovementTime(std::numeric_limits<double>::infinity()); // no limit of its own
    EXPECT_TRUE(std::isinf(planner->getImprovementTime()));
    // Out of range through the parameters: false, the value kept (above 1e9 s OMPL's deadline overflows).
    EXPECT_FALSE(planner->params().setParam("improvement_time", "-1"));
    EXPECT_FALSE(planner->params().setParam("improvement_time", "1e10"));
    EXPECT_TRUE(std::isinf(planner->getImprovementTime()));
}

// The informed set of a path of length d between the foci: semi-major d / 2, semi-minor from the closed
// form sqrt(a^2 - c^2); every sample has |p - f1| + |p - f2| <= d, and the samples reach near the rim.
TEST(AnytimeCurveBiRRT, InformedSetHoldsEveryShorterPath)
{
    const Eigen::Vector2d f1(1.0, 2.0), f2(7.0, 10.0); // 10 m apart: c = 5
    const EllipseSampler set = EllipseSampler::informedSet(f1, f2, 26.0);
    EXPECT_DOUBLE_EQ(set.semiMajor(), 13.0);
    EXPECT_DOUBLE_EQ(set.semiMinor(), 12.0);
    ompl::RNG rng(5);
    double largestSum = 0.0;
    for (int i = 0; i < 20000; ++i)
    {
        const Eigen::Vector2d p = set.sample(rng);
        const double sum = (p - f1).norm() + (p - f2).norm();
        EXPECT_LE(sum, 26.0 + 1e-9);
        largestSum = std::max(largestSum, sum);
    }
    EXPECT_GT(largestSum, 25.9); // not a smaller region
    // A path is never shorter than the chord: a diameter below it (rounding) gives the segment itself.
    EXPECT_DOUBLE_EQ(EllipseSampler::informedSet(f1, f2, 10.0 - 1e-12).semiMinor(), 0.0);
    EXPECT_THROW(EllipseSampler::informedSet(f1, f2, 0.0), std::invalid_argument);
}

// Once focused on a route, the sampler's ellipse no longer grows when the trees stall (it would leave
// the set where shorter routes lie); control: before focusing, growing widens the samples' reach.
TEST(AnytimeCurveBiRRT, FocusedEllipseDoesNotGrow)
{
    const Eigen::Vector2d f1(0.0, 0.0), f2(20.0, 0.0);
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(-1000.0);
    bounds.setHigh(1000.0);
    const auto largestFocalSum = [&](CurveBiRRTSampler &sampler)
    {
        ompl::RNG rng(3);
        double largest = 0.0;
        for (int i = 0; i < 5000; ++i)
        {
            const Eigen::Vector2d p = sampler.drawFromEllipse(rng, bounds, nullptr);
            largest = std::max(largest, (p - f1).norm() + (p - f2).norm());
        }
        return largest;
    };
    CurveBiRRTSampler sampler;
    sampler.startEllipse(f1, f2, 0.6, 1.0);
    const double before = largestFocalSum(sampler);
    sampler.growEllipse(bounds);
    EXPECT_GT(largestFocalSum(sampler), 1.2 * before); // control: it grows by 1.25
    sampler.focusEllipse(30.0);
    for (int i = 0; i < 5; ++i)
        sampler.growEllipse(bounds);
    EXPECT_LE(largestFocalSum(sampler), 30.0 + 1e-9);
}

// "best cost REAL", the property OMPL's Benchmark samples over time, is the solution's cost; switching
// the mode on for a second solve improves on the first solve's route (never worse: it is kept).
TEST(AnytimeCurveBiRRT, BestCostPropertyAndASecondSolve)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto ss = makeScenarioSetup(makeDiskWorld(1));
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    planner->setSeed(1);
    ss->setup();
    const auto &properties = planner->getPlannerProgressProperties();
    ASSERT_EQ(properties.count("best cost REAL"), 1u);
    EXPECT_EQ(properties.at("best cost REAL")(), ompl::toString(std::numeric_limits<double>::infinity()));
    const auto untilIteration = [&](unsigned long n)
    { return ob::PlannerTerminationCondition([&planner, n] { return planner->iterationCount() >= n; }); };
    ASSERT_EQ(ss->solve(untilIteration(ITERATIONS)), ob::PlannerStatus::EXACT_SOLUTION);
    const double first = totalLength(planner->solutionSegments());
    EXPECT_EQ(properties.at("best cost REAL")(), ompl::toString(first));
    planner->setImprovementTime(std::numeric_limits<double>::infinity());
    ASSERT_EQ(ss->solve(untilIteration(planner->iterationCount() + ITERATIONS)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_LT(planner->bestCost(), first);
    EXPECT_EQ(properties.at("best cost REAL")(), ompl::toString(planner->bestCost()));
    EXPECT_EQ(planner->bestCost(), totalLength(planner->solutionSegments()));
}
