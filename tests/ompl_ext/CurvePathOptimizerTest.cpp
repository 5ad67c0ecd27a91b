#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "../support/PathChecks.h"
#include "../support/PlannerTestKit.h"
#include "../support/TestWorlds.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurvePathOptimizer.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    using test::node;
    using test::openWorld;
    using test::spaceOf;

    /** The BVP curves through \e nodes, each split into pieces shorter than 3 m; every leg must exist. */
    std::vector<CurveSegment> throughNodes(const CurvatureStateSpace &space, const std::vector<PathNode> &nodes)
    {
        for (std::size_t k = 0; k + 1 < nodes.size(); ++k)
            EXPECT_TRUE(space.connect(nodes[k], nodes[k + 1]).feasible()) << "leg " << k;
        return test::curvesThrough(space, nodes, 3.0);
    }

    /** A slalom from (0, 0, 0) to (30, 0, 0) through (10, 1) and (20, -1), heading 0 there. */
    std::vector<CurveSegment> wigglyPath(const CurvatureStateSpace &space)
    {
        return throughNodes(space, {node(0.0, 0.0), node(10.0, 1.0), node(20.0, -1.0), node(30.0, 0.0)});
    }

    /** The smallest CollisionWorld clearance of the footprint every 2 cm along \e path. */
    double minClearance(const CollisionWorld &world, const std::vector<CurveSegment> &path)
    {
        double least = std::numeric_limits<double>::infinity();
        for (const PathNode &n : sampleSegments(path, 0.02))
            least = std::min(least, world.clearance(n.pose));
        return least;
    }

    /**
     * Curvature continuity read from the curves: the end curvature of every segment's polynomial equals
     * the start curvature of the next one's, and positions and headings meet. Empty when they do.
     */
    std::string firstJunctionBreak(const std::vector<CurveSegment> &path)
    {
        for (std::size_t i = 1; i < path.size(); ++i)
        {
            const CubicCurvatureCurve &before = path[i - 1].curve;
            const PathNode end = path[i - 1].end();
            const PathNode &start = path[i].start;
            if (std::abs(before.kappaAt(before.length()) - path[i].curve.kappa0()) > 1e-9 ||
                std::abs(path[i].curve.kappa0() - start.kappa) > 1e-12)
                return "curvature jumps at junction " + std::to_string(i);
            if (std::hypot(end.pose.x - start.pose.x, end.pose.y - start.pose.y) > 1e-6 ||
                std::abs(angleDifference(end.pose.theta, start.pose.theta)) > 1e-6)
                return "pose jumps at junction " + std::to_string(i);
        }
        return "";
    }

    /** max |dkappa/ds| and max |kappa| every 2 cm, from the curves' own derivative. */
    void denseLimits(const std::vector<CurveSegment> &path, double &maxKappa, double &maxRate)
    {
        maxKappa = maxRate = 0.0;
        for (const CurveSegment &seg : path)
            for (const PathNode &n : seg.curve.sample(0.02))
            {
                maxKappa = std::max(maxKappa, std::abs(n.kappa));
                maxRate = std::max(maxRate, std::abs(seg.curve.curvatureRateAt(n.s)));
            }
    }

    /**
     * Sign changes between curvature excursions beyond \e threshold, every 5 cm along \e path (what the
     * path-quality benchmark calls wiggles).
     */
    int curvatureSignChanges(const std::vector<CurveSegment> &path, double threshold)
    {
        int changes = 0, lastSign = 0;
        for (const PathNode &n : sampleSegments(path, 0.05))
        {
            if (std::abs(n.kappa) <= threshold)
                continue;
            const int sign = n.kappa > 0.0 ? 1 : -1;
            changes += lastSign != 0 && sign != lastSign ? 1 : 0;
            lastSign = sign;
        }
        return changes;
    }

    /**
     * Straight from (0, 0, 0) to (30, 0, 0), but ending at curvature HOOK_CURVATURE: the last curve must
     * bend right and then left into it, a hook with one curvature sign change.
     */
    constexpr double HOOK_CURVATURE = 0.1;
    /** Curvature below which an excursion does not count here, 1/m. The heading turns by 0 from start to
        end, so a path ending at HOOK_CURVATURE bends the other way somewhere. */
    constexpr double HOOK_THRESHOLD = 0.005;
    std::vector<CurveSegment> hookedPath(const CurvatureStateSpace &space)
    {
        PathNode end = node(30.0, 0.0);
        end.kappa = HOOK_CURVATURE;
        return throughNodes(space, {node(0.0, 0.0), node(15.0, 0.0), end});
    }
} // namespace

// A goal that admits any curvature: with the end curvature free the hook goes (the straight line, whose
// curvature is 0, is the shortest path); with it kept (the default, the control) it stays.
TEST(CurvePathOptimizer, FreeEndCurvatureRemovesTheHookIntoTheGoalSample)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const std::vector<CurveSegment> in = hookedPath(spaceOf(*ss));
    ASSERT_EQ(test::firstPathViolation(sc, in), "");
    ASSERT_GE(curvatureSignChanges(in, HOOK_THRESHOLD), 1);

    CurvePathOptimizer kept(ss->getSpaceInformation());
    ASSERT_FALSE(kept.getFreeEndCurvature());
    const std::vector<CurveSegment> control = kept.optimize(in);
    EXPECT_NEAR(control.back().end().kappa, HOOK_CURVATURE, 1e-9);
    EXPECT_GE(curvatureSignChanges(control, HOOK_THRESHOLD), 1);

    CurvePathOptimizer optimizer(ss->getSpaceInformation());
    optimizer.setFreeEndCurvature(true);
    const std::vector<CurveSegment> out = optimizer.optimize(in);
    std::printf("hook: end kappa %.4f -> %.4f, sign changes %d -> %d, %.4f m -> %.4f m\n", in.back().end().kappa,
                out.back().end().kappa, curvatureSignChanges(in, HOOK_THRESHOLD),
                curvatureSignChanges(out, HOOK_THRESHOLD), totalLength(in), totalLength(out));
    EXPECT_EQ(curvatureSignChanges(out, HOOK_THRESHOLD), 0);
    EXPECT_LT(std::abs(out.back().end().kappa), HOOK_THRESHOLD);
    EXPECT_EQ(test::firstPathViolation(sc, out), "");
    EXPECT_EQ(firstJunctionBreak(out), "");
    EXPECT_LT(optimizer.objective(out), optimizer.objective(in));
    // The end pose is the input's (the goal sample's), only its curvature moved.
    const PathNode a = out.back().end(), b = in.back().end();
    EXPECT_LT(std::hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y), 1e-6);
    EXPECT_LT(std::abs(angleDifference(a.pose.theta, b.pose.theta)), 1e-6);
    EXPECT_EQ(out.front().start.kappa, in.front().start.kappa);
}

// Closed-form bounds: no forward path between the two states is shorter than the 30 m between them, and
// the single BVP curve between them is that chord. The slalom is 30.43 m.
TEST(CurvePathOptimizer, WigglyPathInAnEmptyWorldGetsNoLongerAndCloseToTheChord)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const CurvePathOptimizer optimizer(ss->getSpaceInformation());
    const std::vector<CurveSegment> in = wigglyPath(spaceOf(*ss));
    ASSERT_EQ(test::firstPathViolation(sc, in), "");
    const double chord = spaceOf(*ss).connect(in.front().start, in.back().end()).curve.length();
    ASSERT_NEAR(chord, 30.0, 1e-6);
    ASSERT_GT(totalLength(in), 30.2);

    const std::vector<CurveSegment> out = optimizer.optimize(in);
    std::printf("slalom %.4f m -> %.4f m (chord %.4f m)\n", totalLength(in), totalLength(out), chord);
    EXPECT_EQ(test::firstPathViolation(sc, out), "");
    EXPECT_LE(totalLength(out), totalLength(in));
    EXPECT_GE(totalLength(out), 30.0 - 1e-6);
    EXPECT_LT(totalLength(out), 1.002 * chord);
    EXPECT_LT(optimizer.objective(out), optimizer.objective(in));
    // The start is kept exactly, the end within the curve solver's tolerance.
    EXPECT_EQ(out.front().start.pose.x, in.front().start.pose.x);
    EXPECT_EQ(out.front().start.pose.y, in.front().start.pose.y);
    EXPECT_EQ(out.front().start.pose.theta, in.front().start.pose.theta);
    EXPECT_EQ(out.front().start.kappa, in.front().start.kappa);
    const PathNode a = out.back().end(), b = in.back().end();
    EXPECT_LT(std::hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y), 1e-6);
    EXPECT_NEAR(a.kappa, b.kappa, 1e-9);
    for (const CurveSegment &piece : out)
        EXPECT_LT(piece.curve.length(), optimizer.getMaxPieceLength());
}

TEST(CurvePathOptimizer, EveryJunctionIsCurvatureContinuousAndTheLimitsHoldEverywhere)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const CurvePathOptimizer optimizer(ss->getSpaceInformation());
    // Sharper than the slalom: 1.2 m off the axis each way over 10 m legs.
    const std::vector<CurveSegment> in =
        throughNodes(spaceOf(*ss), {node(0.0, 0.0), node(10.0, 1.2), node(20.0, -1.2), node(30.0, 0.0)});
    ASSERT_EQ(test::firstPathViolation(sc, in), "");
    const std::vector<CurveSegment> out = optimizer.optimize(in);
    ASSERT_LT(optimizer.objective(out), optimizer.objective(in)); // it did change the path
    double inKappa = 0.0, inRate = 0.0;
    denseLimits(in, inKappa, inRate);
    std::printf("input max |kappa| %.4f, max |dkappa/ds| %.4f\n", inKappa, inRate);
    EXPECT_EQ(firstJunctionBreak(out), "");
    double maxKappa = 0.0, maxRate = 0.0;
    denseLimits(out, maxKappa, maxRate);
    EXPECT_LE(maxKappa, sc.vehicle.maxCurvature * (1.0 + CURVE_LIMIT_TOLERANCE));
    EXPECT_LE(maxRate, sc.vehicle.maxCurvatureRate * (1.0 + CURVE_LIMIT_TOLERANCE));
    // Control: a path with a curvature jump is reported by the same check.
    std::vector<CurveSegment> broken = out;
    broken[broken.size() / 2].curve = CubicCurvatureCurve(broken[broken.size() / 2].curve.kappa0() + 0.01, 0.0, 0.0,
                                                          0.0, broken[broken.size() / 2].curve.length());
    EXPECT_NE(firstJunctionBreak(broken), "");
}

// Real inputs: planner paths of disk worlds 1..12, shortcut, then optimised. Every result passes the
// independent dense checks (exact rectangle every 2 cm, limits, continuity, ends), is clear in the
// collision world's own clearance every 2 cm, is G2 from its curves, keeps both limits on its curves'
// own curvature and derivative every 2 cm, and is no worse by the objective.
TEST(CurvePathOptimizer, DiskWorldResultsStayValidAndNoWorse)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    int improved = 0, solved = 0;
    double inSum = 0.0, outSum = 0.0;
    for (unsigned seed = 1; seed <= 12; ++seed)
    {
        SCOPED_TRACE("disk world " + std::to_string(seed));
        const Scenario sc = makeDiskWorld(seed);
        ScenarioPlanningOptions options;
        options.seed = seed;
        options.shortcut = true;
        const ScenarioPlan plan = planScenario(sc, 5.0, options);
        if (!plan.solved())
            continue;
        ++solved;
        const CurvePathOptimizer optimizer(plan.setup->getSpaceInformation());
        const std::vector<CurveSegment> out = optimizer.optimize(plan.segments);
        ASSERT_FALSE(out.empty());
        EXPECT_EQ(test::firstPathViolation(sc, out), "");
        EXPECT_EQ(firstJunctionBreak(out), "");
        double maxKappa = 0.0, maxRate = 0.0;
        denseLimits(out, maxKappa, maxRate);
        EXPECT_LE(maxKappa, sc.vehicle.maxCurvature * (1.0 + CURVE_LIMIT_TOLERANCE));
        EXPECT_LE(maxRate, sc.vehicle.maxCurvatureRate * (1.0 + CURVE_LIMIT_TOLERANCE));
        EXPECT_GT(minClearance(CollisionWorld(sc), out), 0.0);
        const double jIn = optimizer.objective(plan.segments), jOut = optimizer.objective(out);
        EXPECT_LE(jOut, jIn);
        EXPECT_EQ(out.front().start.pose.x, plan.segments.front().start.pose.x);
        EXPECT_EQ(out.front().start.pose.y, plan.segments.front().start.pose.y);
        const PathNode a = out.back().end(), b = plan.segments.back().end();
        EXPECT_LT(std::hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y), 1e-6);
        improved += jOut < jIn - 1e-3 ? 1 : 0;
        inSum += totalLength(plan.segments);
        outSum += totalLength(out);
    }
    std::printf("optimiser: %d of %d paths better by the objective, total length %.1f -> %.1f m\n", improved, solved,
                inSum, outSum);
    EXPECT_GE(solved, 10);
    EXPECT_GE(improved, solved / 2); // the optimiser does act on real paths
}

TEST(CurvePathOptimizer, FallsBackToTheInputWhenNothingIsValidOrTimeIsUp)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const std::vector<CurveSegment> in = wigglyPath(spaceOf(*ss));
    const auto unchanged = [&in](const std::vector<CurveSegment> &out)
    {
        if (out.size() != in.size())
            return false;
        for (std::size_t i = 0; i < in.size(); ++i)
            if (out[i].curve.length() != in[i].curve.length() || out[i].start.pose.x != in[i].start.pose.x ||
                out[i].start.pose.y != in[i].start.pose.y || out[i].start.kappa != in[i].start.kappa)
                return false;
        return true;
    };
    {
        // Control: with the space's own validators the path changes.
        const CurvePathOptimizer optimizer(ss->getSpaceInformation());
        EXPECT_FALSE(unchanged(optimizer.optimize(in)));
        EXPECT_TRUE(unchanged(optimizer.optimize(in, ob::PlannerTerminationCondition([] { return true; }))));
    }
    ss->getSpaceInformation()->setMotionValidator(std::make_shared<test::RejectEverything>(ss->getSpaceInformation()));
    const CurvePathOptimizer strict(ss->getSpaceInformation());
    EXPECT_TRUE(unchanged(strict.optimize(in)));
}

// A straight 30 m path passing 0.28 m from a disk: with the clearance term off, the chord is optimal
// and stays; with a margin of 0.8 m the path moves away from the disk.
TEST(CurvePathOptimizer, ClearanceTermMovesThePathAwayFromObstacles)
{
    Scenario sc = openWorld();
    test::addDisk(sc, 15.0, 2.4, 1.0);
    const auto ss = makeScenarioSetup(sc);
    const std::vector<CurveSegment> in = throughNodes(spaceOf(*ss), {node(0.0, 0.0), node(30.0, 0.0)});
    const CollisionWorld world(sc);
    const double before = minClearance(world, in);
    ASSERT_GT(before, 0.2);
    ASSERT_LT(before, 0.35);

    CurvePathOptimizer optimizer(ss->getSpaceInformation());
    optimizer.setClearanceMargin(0.0);
    const std::vector<CurveSegment> off = optimizer.optimize(in);
    EXPECT_NEAR(totalLength(off), 30.0, 1e-6);
    optimizer.setClearanceMargin(0.8);
    optimizer.setClearanceWeight(5.0);
    const std::vector<CurveSegment> on = optimizer.optimize(in);
    EXPECT_EQ(test::firstPathViolation(sc, on), "");
    EXPECT_GE(minClearance(world, off), before - 1e-9);
    EXPECT_GT(minClearance(world, on), minClearance(world, off) + 0.05);
}

// The injected clearance (a wall 1 m below the x-axis, seen by the optimiser only) replaces the world's.
TEST(CurvePathOptimizer, AnInjectedClearanceFunctionReplacesTheWorlds)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const std::vector<CurveSegment> in = throughNodes(spaceOf(*ss), {node(0.0, 0.0), node(30.0, 0.0)});
    CurvePathOptimizer optimizer(ss->getSpaceInformation());
    optimizer.setClearanceMargin(1.5);
    optimizer.setClearanceWeight(5.0);
    const auto highest = [](const std::vector<CurveSegment> &path)
    {
        double y = -std::numeric_limits<double>::infinity();
        for (const PathNode &n : sampleSegments(path, 0.05))
            y = std::max(y, n.pose.y);
        return y;
    };
    EXPECT_LT(highest(optimizer.optimize(in)), 1e-6); // the empty world: nothing to move away from
    optimizer.setClearanceFunction([](const Pose2 &pose) { return pose.y + 1.0; });
    const std::vector<CurveSegment> out = optimizer.optimize(in);
    EXPECT_EQ(test::firstPathViolation(sc, out), "");
    EXPECT_GT(highest(out), 0.1);
}

TEST(CurvePathOptimizer, RejectsBadSettingsAndOtherSpaces)
{
    const auto ss = makeScenarioSetup(openWorld());
    CurvePathOptimizer o(ss->getSpaceInformation());
    EXPECT_THROW(o.setClearanceMargin(-0.1), ompl::Exception);
    EXPECT_THROW(o.setClearanceMargin(NAN), ompl::Exception);
    EXPECT_THROW(o.setClearanceWeight(-1.0), ompl::Exception);
    EXPECT_THROW(o.setCurvatureRateWeight(INFINITY), ompl::Exception);
    EXPECT_THROW(o.setWindowJunctions(0), ompl::Exception);
    EXPECT_THROW(o.setMaxPieceLength(0.0), ompl::Exception);
    EXPECT_THROW(o.setMaxJunctionSpacing(-1.0), ompl::Exception);
    EXPECT_TRUE(o.optimize({}).empty());
    auto se2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
    EXPECT_THROW(CurvePathOptimizer{se2}, ompl::Exception);
}

// planScenario() runs the optimiser after the shortcut when asked and reports its time; rawLength stays
// the planner's length.
TEST(CurvePathOptimizer, PlanScenarioRunsItAfterTheShortcut)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scenario sc = makeDiskWorld(3);
    ScenarioPlanningOptions options;
    options.seed = 3;
    options.shortcut = true;
    const ScenarioPlan shortcut = planScenario(sc, 5.0, options);
    options.optimize = true;
    options.optimizeTimeLimit = 5.0;
    const ScenarioPlan optimized = planScenario(sc, 5.0, options);
    ASSERT_TRUE(shortcut.solved());
    ASSERT_TRUE(optimized.solved());
    EXPECT_EQ(optimized.rawLength, shortcut.rawLength);
    EXPECT_EQ(shortcut.optimizeMs, 0.0);
    EXPECT_GT(optimized.optimizeMs, 0.0);
    EXPECT_NEAR(optimized.length, totalLength(optimized.segments), 1e-12);
    const CurvePathOptimizer optimizer(optimized.setup->getSpaceInformation());
    EXPECT_LT(optimizer.objective(optimized.segments), optimizer.objective(shortcut.segments));
    EXPECT_EQ(test::firstPathViolation(sc, optimized.segments), "");
}
