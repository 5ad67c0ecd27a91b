#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "../../support/PathChecks.h"
#include "../../support/PlannerTestKit.h"
#include "../../support/TestWorlds.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/CurvePathShortcutter.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    /**
     * A hand-made detour A -> B -> C through (15, 3) with heading 0 there, each leg the curve between the
     * states (two lane changes of 3 m over 15 m: |kappa| <= 0.08, rate <= 0.011, within the limits), split.
     */
    std::vector<CurveSegment> detour(const CurvatureStateSpace &space, double maxPiece)
    {
        return test::curvesThrough(space, {test::node(0.0, 0.0), test::node(15.0, 3.0), test::node(30.0, 0.0)},
                                   maxPiece);
    }
} // namespace

using test::openWorld;
using test::RejectEverything;
using test::spaceOf;

TEST(CurvePathShortcutter, DetourInAnEmptyWorldBecomesTheStraightLine)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const CurvePathShortcutter shortcutter(ss->getSpaceInformation());
    const std::vector<CurveSegment> in = detour(spaceOf(*ss), shortcutter.getMaxPieceLength());
    ASSERT_EQ(test::firstPathViolation(sc, in), "");
    ASSERT_GT(totalLength(in), 30.5);
    const std::vector<CurveSegment> out = shortcutter.shortcut(in);
    // Closed form: between two collinear states at curvature 0 the only curve is the 30 m chord.
    EXPECT_NEAR(totalLength(out), 30.0, 1e-6);
    for (const PathNode &n : sampleSegments(out, 0.05))
    {
        EXPECT_NEAR(n.pose.y, 0.0, 1e-6);
        EXPECT_NEAR(n.kappa, 0.0, 1e-6);
    }
    // The fewest equal pieces shorter than 3 m.
    EXPECT_EQ(out.size(), static_cast<std::size_t>(std::floor(totalLength(out) / 3.0)) + 1);
    for (const CurveSegment &piece : out)
        EXPECT_NEAR(piece.curve.length(), totalLength(out) / static_cast<double>(out.size()), 1e-9);
    EXPECT_EQ(test::firstPathViolation(sc, out), "");
}

TEST(CurvePathShortcutter, KeepsOutOfObstaclesTheStraightLineWouldHit)
{
    Scenario sc = openWorld();
    test::addDisk(sc, 15.0, 0.0, 1.0);
    const auto ss = makeScenarioSetup(sc);
    const CurvePathShortcutter shortcutter(ss->getSpaceInformation());
    const std::vector<CurveSegment> in = detour(spaceOf(*ss), shortcutter.getMaxPieceLength());
    ASSERT_EQ(test::firstPathViolation(sc, in), "");
    const std::vector<CurveSegment> out = shortcutter.shortcut(in);
    EXPECT_EQ(test::firstPathViolation(sc, out), "");
    EXPECT_LE(totalLength(out), totalLength(in));
    EXPECT_GT(totalLength(out), 30.1); // it still goes round the disk (the chord would hit it)
}

// With pieces as long as the whole curve no piece vertex lands near the disk: only the check along
// the curve keeps the chord out.
TEST(CurvePathShortcutter, ChecksAlongTheCurveNotOnlyAtPieceVertices)
{
    Scenario sc = openWorld();
    test::addDisk(sc, 15.0, 0.0, 1.0);
    const auto ss = makeScenarioSetup(sc);
    CurvePathShortcutter shortcutter(ss->getSpaceInformation());
    shortcutter.setMaxPieceLength(100.0);
    const std::vector<CurveSegment> out = shortcutter.shortcut(detour(spaceOf(*ss), 3.0));
    EXPECT_GT(totalLength(out), 30.1);
    for (const PathNode &n : sampleSegments(out, 0.02))
        ASSERT_FALSE(rectangleHitsStaticObstacle(n.pose, sc)) << "at s = " << n.s;
}

TEST(CurvePathShortcutter, AsksTheApplicationsMotionValidatorAndHonoursTheTerminationCondition)
{
    const Scenario sc = openWorld();
    const auto ss = makeScenarioSetup(sc);
    const std::vector<CurveSegment> in = detour(spaceOf(*ss), 3.0);
    {
        const CurvePathShortcutter expired(ss->getSpaceInformation());
        const std::vector<CurveSegment> out =
            expired.shortcut(in, ob::PlannerTerminationCondition([] { return true; }));
        ASSERT_EQ(out.size(), in.size());
        EXPECT_EQ(totalLength(out), totalLength(in));
    }
    ss->getSpaceInformation()->setMotionValidator(std::make_shared<RejectEverything>(ss->getSpaceInformation()));
    const CurvePathShortcutter strict(ss->getSpaceInformation());
    const std::vector<CurveSegment> out = strict.shortcut(in);
    ASSERT_EQ(out.size(), in.size());
    for (std::size_t i = 0; i < in.size(); ++i)
        EXPECT_EQ(out[i].curve.length(), in[i].curve.length());
}

TEST(CurvePathShortcutter, RejectsBadSettingsAndOtherSpaces)
{
    const auto ss = makeScenarioSetup(openWorld());
    CurvePathShortcutter s(ss->getSpaceInformation());
    EXPECT_THROW(s.setMaxShortcutLength(0.0), ompl::Exception);
    EXPECT_THROW(s.setMaxShortcutLength(NAN), ompl::Exception);
    EXPECT_THROW(s.setMaxPieceLength(-1.0), ompl::Exception);
    EXPECT_THROW(s.setMaxPieceLength(INFINITY), ompl::Exception);
    auto se2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
    EXPECT_THROW(CurvePathShortcutter{se2}, ompl::Exception);
}

namespace
{
    int cuspCount(const std::vector<CurveSegment> &path)
    {
        int cusps = 0;
        for (std::size_t k = 1; k < path.size(); ++k)
            cusps += path[k].start.reverse != path[k - 1].start.reverse;
        return cusps;
    }
} // namespace

// A route that goes 12 m, backs 4 m and goes on 22 m to the goal 30 m ahead: per stretch nothing is
// shorter, across the cusps the 30 m chord is (closed form: collinear states at curvature 0), forward,
// without a cusp. The same route ending 5 m behind the start (forward 10 m, back 15 m) becomes the
// 5 m straight back. Paths without a cusp are not touched.
TEST(CurvePathShortcutter, DrivesOutCuspsTheRouteDoesNotNeed)
{
    Scenario sc = openWorld();
    sc.vehicle.maxReverseSpeed = 1.5;
    const auto ss = makeScenarioSetup(sc);
    const CurvatureStateSpace &space = spaceOf(*ss);
    ASSERT_TRUE(space.reversing());
    CurvePathShortcutter shortcutter(ss->getSpaceInformation());
    const double piece = shortcutter.getMaxPieceLength();
    const std::vector<CurveSegment> backAndForth = test::curvesThrough(
        space, {test::node(0, 0), test::node(12, 0), test::node(8, 0), test::node(30, 0)}, piece, {false, true, false});
    ASSERT_EQ(cuspCount(backAndForth), 2);
    ASSERT_EQ(test::firstPathViolation(sc, backAndForth), "");
    const std::vector<CurveSegment> perStretch = processPerStretch(
        backAndForth, [&](const std::vector<CurveSegment> &stretch) { return shortcutter.shortcut(stretch); });
    EXPECT_EQ(cuspCount(perStretch), 2);
    // One straight run along y = 0 of the given direction and length, no cusp, passing the dense check.
    const auto expectStraightRun = [&](const std::vector<CurveSegment> &out, bool reverse, double length)
    {
        EXPECT_EQ(cuspCount(out), 0);
        EXPECT_EQ(out.front().start.reverse, reverse);
        EXPECT_NEAR(totalLength(out), length, 1e-6);
        EXPECT_EQ(test::firstPathViolation(sc, out), "");
        for (const PathNode &n : sampleSegments(out, 0.05))
            EXPECT_NEAR(n.pose.y, 0.0, 1e-6);
    };
    expectStraightRun(shortcutter.shortcutAcrossCusps(backAndForth), false, 30.0);

    sc.goal.pose = {-5.0, 0.0, 0.0};
    const std::vector<CurveSegment> overshoot =
        test::curvesThrough(space, {test::node(0, 0), test::node(10, 0), test::node(-5, 0)}, piece, {false, true});
    ASSERT_EQ(cuspCount(overshoot), 1);
    expectStraightRun(shortcutter.shortcutAcrossCusps(overshoot), true, 5.0);

    const std::vector<CurveSegment> forward = detour(space, piece);
    const std::vector<CurveSegment> same = shortcutter.shortcutAcrossCusps(forward);
    ASSERT_EQ(same.size(), forward.size());
    for (std::size_t k = 0; k < same.size(); ++k)
        EXPECT_EQ(same[k].curve.length(), forward[k].curve.length());
    EXPECT_THROW(shortcutter.setReversingCosts({0.5, 5.0}), std::invalid_argument);
}

// Property over disk worlds: every shortened path passes the independent checks (exact rectangle every
// 2 cm, limits, curvature continuity, forward, edges shorter than the car, start, goal region), is
// never longer, starts exactly where the planner's did and ends where it ended, and is the same when
// computed twice; and the shortcut does shorten every path. Disk worlds 1..20 are all solved within an
// iteration budget (so the paths depend on the seed alone).
TEST(CurvePathShortcutter, DiskWorldPathsStayValidAndGetShorter)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    int solved = 0, shorter = 0;
    double rawSum = 0.0, outSum = 0.0;
    for (unsigned seed = 1; seed <= 20; ++seed)
    {
        const Scenario sc = makeDiskWorld(seed);
        const auto ss = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(seed);
        const ob::PlannerTerminationCondition budget([&planner] { return planner->iterationCount() >= 20000; });
        ASSERT_EQ(ss->solve(budget), ob::PlannerStatus::EXACT_SOLUTION) << "disk world " << seed;
        ++solved;
        const std::vector<CurveSegment> &in = planner->solutionSegments();
        const CurvePathShortcutter shortcutter(ss->getSpaceInformation());
        const std::vector<CurveSegment> out = shortcutter.shortcut(in);
        SCOPED_TRACE("disk world " + std::to_string(seed));
        ASSERT_FALSE(out.empty());
        EXPECT_EQ(test::firstPathViolation(sc, out), "");
        EXPECT_LE(totalLength(out), totalLength(in) + 1e-12);
        EXPECT_EQ(out.front().start.pose.x, in.front().start.pose.x);
        EXPECT_EQ(out.front().start.pose.y, in.front().start.pose.y);
        EXPECT_EQ(out.front().start.kappa, in.front().start.kappa);
        const PathNode a = out.back().end(), b = in.back().end();
        EXPECT_LT(std::hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y), 1e-6);
        EXPECT_NEAR(a.kappa, b.kappa, 1e-9);
        const std::vector<CurveSegment> again = shortcutter.shortcut(in);
        ASSERT_EQ(again.size(), out.size());
        for (std::size_t i = 0; i < out.size(); ++i)
            EXPECT_EQ(again[i].curve.length(), out[i].curve.length());
        // Every path gets shorter, by more than 0.1 m except world 20's (45.60 -> 45.52 m).
        EXPECT_LT(totalLength(out), totalLength(in) - (seed == 20 ? 0.05 : 0.1));
        shorter += totalLength(out) < totalLength(in) - 0.1 ? 1 : 0;
        // Control: with no time to work the shortcutter returns the path unchanged, which the check above
        // would report.
        const std::vector<CurveSegment> untouched =
            shortcutter.shortcut(in, ob::PlannerTerminationCondition([] { return true; }));
        EXPECT_EQ(totalLength(untouched), totalLength(in));
        rawSum += totalLength(in);
        outSum += totalLength(out);
    }
    std::printf("shortcut: %d of %d paths shorter by > 0.1 m, total length %.1f -> %.1f m\n", shorter, solved, rawSum,
                outSum);
    EXPECT_EQ(solved, 20);
    EXPECT_EQ(shorter, 19);
    EXPECT_LT(outSum, 0.97 * rawSum); // 977.0 -> 922.8 m
}
