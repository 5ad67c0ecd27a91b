#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "../../support/PathChecks.h"
#include "../../support/TestWorlds.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/EllipseSampler.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/planner/TreeConnector.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

using namespace lastmile;
using lastmile::test::addDisk;
namespace ob = ompl::base;

namespace
{
    struct PlanRun
    {
        std::shared_ptr<ompl::geometric::SimpleSetup> ss;
        std::shared_ptr<CurveBiRRT> planner;
        ob::PlannerStatus status;
    };

    /**
     * Solves run to an iteration budget, never to a time limit, so that a result depends on the seed alone.
     * 20 000 iterations: the disk worlds 1..30 need at most 4 221 (world 4).
     */
    constexpr unsigned long ITERATION_BUDGET = 20000;

    /** Ends a solve once \e planner has run \e n iterations since its last clear(). */
    ob::PlannerTerminationCondition afterIterations(const std::shared_ptr<CurveBiRRT> &planner, unsigned long n)
    {
        return ob::PlannerTerminationCondition([planner, n] { return planner->iterationCount() >= n; });
    }

    PlanRun plan(const Scenario &sc, unsigned seed, unsigned long iterations = ITERATION_BUDGET,
                 const std::string &sampling = "gmm")
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        PlanRun r;
        r.ss = makeScenarioSetup(sc);
        r.planner = std::dynamic_pointer_cast<CurveBiRRT>(r.ss->getPlanner());
        r.planner->setSeed(seed);
        r.planner->setSampling(sampling);
        r.status = r.ss->solve(afterIterations(r.planner, iterations));
        return r;
    }

    /** The disk world's start, bounds and vehicle without obstacles, the goal at (15, 3, 0). */
    Scenario openWorldGoalAhead()
    {
        Scenario sc = makeDiskWorld(1);
        sc.staticObstacles.clear();
        sc.goal.pose = {15.0, 3.0, 0.0};
        return sc;
    }

    /** Start (0, 0, 0), goal (9, 0, 0) enclosed by four walls (unsolvable), no other obstacle. */
    Scenario walledInGoal(const Bounds &bounds)
    {
        Scenario sc = makeDiskWorld(1);
        sc.staticObstacles.clear();
        sc.bounds = bounds;
        sc.start.pose = {0.0, 0.0, 0.0};
        sc.goal.pose = {9.0, 0.0, 0.0};
        const double walls[4][4] = {{5, -5, 6, 5}, {13, -5, 14, 5}, {5, 4, 14, 5}, {5, -5, 14, -4}};
        for (const auto &w : walls)
        {
            PolygonObstacle wall;
            wall.vertices = {{w[0], w[1]}, {w[2], w[1]}, {w[2], w[3]}, {w[0], w[3]}};
            sc.staticObstacles.emplace_back(std::move(wall));
        }
        return sc;
    }

    void checkPath(const Scenario &sc, const std::vector<CurveSegment> &segs)
    {
        ASSERT_FALSE(segs.empty());
        EXPECT_EQ(test::firstPathViolation(sc, segs), "");
    }
} // namespace

// Disk worlds 1..30, each planned with its own seed: every one is solved within the iteration budget
// and its path passes the independent checks. (The success rate within a time limit is a speed
// figure: bench_planner --benchmark_filter=DiskWorld measures it.)
TEST(CurveBiRRT, DiskWorldsAreSolvedAndPathsCheckedIndependently)
{
    for (int seed = 1; seed <= 30; ++seed)
    {
        const Scenario sc = makeDiskWorld(static_cast<std::uint64_t>(seed));
        const PlanRun r = plan(sc, static_cast<unsigned>(seed));
        ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION) << "disk world " << seed;
        const std::vector<CurveSegment> &path = r.planner->solutionSegments();
        checkPath(sc, path);
        // Control: a 5 cm disk put on the path's middle vertex is found by the same checks.
        Scenario blocked = sc;
        const Pose2 &middle = path[path.size() / 2].start.pose;
        addDisk(blocked, middle.x, middle.y, 0.05);
        EXPECT_NE(test::firstPathViolation(blocked, path).find("collision"), std::string::npos)
            << "disk world " << seed;
    }
}

TEST(CurveBiRRT, OffGridStartCurvatureGivesContinuousPath)
{
    Scenario sc = openWorldGoalAhead();
    sc.start.kappa = 0.0371; // not a table level
    for (unsigned seed = 1; seed <= 5; ++seed)
    {
        const PlanRun r = plan(sc, seed);
        ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION) << "seed " << seed;
        checkPath(sc, r.planner->solutionSegments());
    }
}

// Two planners in one process: each nearest-neighbour structure draws its own OMPL random seed, so
// this also catches results that depend on its traversal order (ties between co-located nodes).
TEST(CurveBiRRT, SameSeedSamePathInADiskWorld)
{
    for (const unsigned seed : {4u, 13u})
    {
        const Scenario sc = makeDiskWorld(seed);
        const PlanRun a = plan(sc, seed), b = plan(sc, seed);
        ASSERT_TRUE(a.status == ob::PlannerStatus::EXACT_SOLUTION);
        ASSERT_TRUE(b.status == ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_EQ(a.planner->nodeCount(), b.planner->nodeCount()) << "world " << seed;
        EXPECT_EQ(a.planner->iterationCount(), b.planner->iterationCount()) << "world " << seed;
        EXPECT_EQ(totalLength(a.planner->solutionSegments()), totalLength(b.planner->solutionSegments()));
        // The trees come out in the same order too (pictures, PlannerData), not in the structures' own.
        for (const int tag : {CurveBiRRT::START_TREE_TAG, CurveBiRRT::GOAL_TREE_TAG})
        {
            const auto ea = a.planner->treeEdges(tag), eb = b.planner->treeEdges(tag);
            ASSERT_EQ(ea.size(), eb.size());
            for (std::size_t i = 0; i < ea.size(); ++i)
                ASSERT_EQ(ea[i].start.pose.x, eb[i].start.pose.x)
                    << "world " << seed << " tree " << tag << " edge " << i;
        }
        ob::PlannerData da(a.ss->getSpaceInformation()), db(b.ss->getSpaceInformation());
        a.planner->getPlannerData(da);
        b.planner->getPlannerData(db);
        ASSERT_EQ(da.numVertices(), db.numVertices());
        for (unsigned i = 0; i < da.numVertices(); ++i)
            ASSERT_EQ(CurvatureStateSpace::toNode(da.getVertex(i).getState()).pose.x,
                      CurvatureStateSpace::toNode(db.getVertex(i).getState()).pose.x)
                << "world " << seed << " vertex " << i;
    }
}

TEST(CurveBiRRT, SameSeedSamePath)
{
    const Scenario sc = makeDiskWorld(4);
    Scenario easy = sc;
    easy.staticObstacles.clear();
    easy.goal.pose = {15.0, 3.0, 0.0};
    const PlanRun a = plan(easy, 9), b = plan(easy, 9);
    ASSERT_EQ(a.status.asString(), b.status.asString());
    ASSERT_EQ(a.planner->solutionSegments().size(), b.planner->solutionSegments().size());
    for (std::size_t i = 0; i < a.planner->solutionSegments().size(); ++i)
        EXPECT_EQ(a.planner->solutionSegments()[i].start.pose.x, b.planner->solutionSegments()[i].start.pose.x);
    EXPECT_EQ(a.planner->samples().size(), b.planner->samples().size());
    // clear() and solve again: the same goal roots, the same path.
    a.planner->clear();
    ASSERT_TRUE(a.ss->solve(afterIterations(a.planner, ITERATION_BUDGET)) == ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(a.planner->solutionSegments().size(), b.planner->solutionSegments().size());
    for (std::size_t i = 0; i < a.planner->solutionSegments().size(); ++i)
        EXPECT_EQ(a.planner->solutionSegments()[i].start.pose.x, b.planner->solutionSegments()[i].start.pose.x);
}

// An unsolvable world ends when the termination condition says so: after exactly the budget's
// iterations, without a path.
TEST(CurveBiRRT, UnsolvableWorldStopsAtTheTerminationCondition)
{
    Scenario sc = makeDiskWorld(1);
    sc.staticObstacles.clear();
    // A wall across the whole world between start and goal.
    PolygonObstacle wall;
    wall.vertices = {{-5, 9}, {25, 9}, {25, 10}, {-5, 10}};
    sc.staticObstacles.emplace_back(std::move(wall));
    const PlanRun r = plan(sc, 1, 3000);
    EXPECT_TRUE(r.status == ob::PlannerStatus::TIMEOUT);
    EXPECT_EQ(r.planner->iterationCount(), 3000u);
    EXPECT_TRUE(r.planner->solutionSegments().empty());
}

TEST(CurveBiRRT, InvalidStartAndGoal)
{
    Scenario sc = makeDiskWorld(1);
    addDisk(sc, 0.0, 0.0, 1.0);
    EXPECT_TRUE(plan(sc, 1).status == ob::PlannerStatus::INVALID_START);
    sc = makeDiskWorld(1);
    addDisk(sc, 20.0, 20.0, 1.0);
    // Every state of the goal's fixed sample list is in collision: said at once, before any iteration
    // (OMPL's PlannerInputStates would wait for more goal samples until the budget is spent).
    const PlanRun r = plan(sc, 1);
    EXPECT_TRUE(r.status == ob::PlannerStatus::INVALID_GOAL);
    EXPECT_EQ(r.planner->iterationCount(), 0u);
}

TEST(CurveBiRRT, OmplPathCheckLengthInterpolate)
{
    const Scenario sc = openWorldGoalAhead();
    PlanRun r = plan(sc, 1);
    ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION);
    ompl::geometric::PathGeometric path = r.ss->getSolutionPath();
    EXPECT_TRUE(path.check());
    EXPECT_NEAR(path.length(), totalLength(r.planner->solutionSegments()), 1e-6);
    const std::size_t before = path.getStateCount();
    path.interpolate(200);
    EXPECT_EQ(path.getStateCount(), 200u);
    EXPECT_GT(path.getStateCount(), before);
    EXPECT_TRUE(path.check());
}

// The solution the planner reports through the ProblemDefinition tells its length without solving
// every edge again, and the same length: the oracle is PathGeometric's own sum of distance() over a
// sliced copy. Once a state is changed in place, it is that sum again, not the route's.
TEST(CurveBiRRT, ReportedPathLengthIsTheRoutesUntilItsStatesChange)
{
    const Scenario sc = makeDiskWorld(3);
    PlanRun r = plan(sc, 1);
    ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION);
    const ob::PathPtr reported = r.ss->getProblemDefinition()->getSolutionPath();
    auto &geometric = *reported->as<ompl::geometric::PathGeometric>();
    ASSERT_GE(geometric.getStateCount(), 3u);
    const double arc = totalLength(r.planner->solutionSegments());
    EXPECT_DOUBLE_EQ(reported->length(), arc);
    EXPECT_NEAR(ompl::geometric::PathGeometric(geometric).length(), arc, 1e-6 * arc);

    auto *moved = geometric.getState(1)->as<CurvatureStateSpace::StateType>();
    moved->setX(moved->getX() + 0.5);
    const double changed = ompl::geometric::PathGeometric(geometric).length();
    EXPECT_GT(std::abs(changed - arc), 1e-3);
    EXPECT_DOUBLE_EQ(reported->length(), changed);
}

namespace
{
    /** A rule of the user's that the obstacle world does not know: no car centre in 7 < x < 9, y < 6. */
    bool inVirtualWall(const ob::State *s)
    {
        const auto *c = s->as<CurvatureStateSpace::StateType>();
        return c->getX() > 7.0 && c->getX() < 9.0 && c->getY() < 6.0;
    }

    /** A user's validity checker: the footprint checks plus the virtual wall. */
    struct WallValidityChecker : FootprintValidityChecker
    {
        using FootprintValidityChecker::FootprintValidityChecker;
        bool isValid(const ob::State *s) const override
        {
            return !inVirtualWall(s) && FootprintValidityChecker::isValid(s);
        }
    };

    /** A user's motion validator: lastmile's checks plus "no motion ends in the virtual wall". */
    struct WallMotionValidator : ob::MotionValidator
    {
        explicit WallMotionValidator(const ob::SpaceInformationPtr &si)
            : ob::MotionValidator(si), inner(std::make_shared<CurveMotionValidator>(si))
        {
        }
        bool checkMotion(const ob::State *a, const ob::State *b) const override
        {
            ++calls;
            return !inVirtualWall(b) && inner->checkMotion(a, b);
        }
        bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override
        {
            ++calls;
            return !inVirtualWall(b) && inner->checkMotion(a, b, last);
        }
        std::shared_ptr<CurveMotionValidator> inner;
        mutable unsigned long calls{0};
    };

    /** Open world, start (0, 0, 0), goal (15, 3, 0): the straight way runs through the virtual wall. */
    Scenario virtualWallWorld()
    {
        Scenario sc = openWorldGoalAhead();
        sc.goal.pose = {15.0, 3.0, 0.0};
        return sc;
    }
} // namespace

// A user's checker with rules of its own (here a FootprintValidityChecker subclass) is asked for the
// states along every edge and for every path vertex, not bypassed by the world's own motion check:
// without that the path ran through the wall and check() failed. Oracle: the user's checker on 2000
// states of OMPL's own interpolation of the path.
TEST(CurveBiRRT, HonoursAUsersValidityCheckerAlongEveryEdge)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scenario sc = virtualWallWorld();
    auto ss = makeScenarioSetup(sc);
    const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
    si->setStateValidityChecker(std::make_shared<WallValidityChecker>(si, std::make_shared<const CollisionWorld>(sc)));
    std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner())->setSeed(3);
    ASSERT_EQ(ss->solve(afterIterations(std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner()), ITERATION_BUDGET)),
              ob::PlannerStatus::EXACT_SOLUTION);
    ompl::geometric::PathGeometric path = ss->getSolutionPath();
    EXPECT_TRUE(path.check());
    path.interpolate(2000);
    std::size_t inWall = 0;
    for (const ob::State *s : path.getStates())
        inWall += inVirtualWall(s) ? 1 : 0;
    EXPECT_EQ(inWall, 0u);
}

// A motion validator of the user's own is kept (not replaced by the planner's) and asked for every edge,
// so the returned path passes PathGeometric::check() with it.
TEST(CurveBiRRT, HonoursAUsersMotionValidatorForEveryEdge)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scenario sc = virtualWallWorld();
    auto ss = makeScenarioSetup(sc);
    const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
    auto validator = std::make_shared<WallMotionValidator>(si);
    si->setMotionValidator(validator);
    std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner())->setSeed(3);
    ASSERT_EQ(ss->solve(afterIterations(std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner()), ITERATION_BUDGET)),
              ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GT(validator->calls, 0u);
    ompl::geometric::PathGeometric path = ss->getSolutionPath();
    EXPECT_TRUE(path.check());
    for (const ob::State *s : path.getStates())
        EXPECT_FALSE(inVirtualWall(s));
}

// OMPL's Benchmark logs the motion validator's valid/invalid counts ("valid segment fraction"): the
// planner's own edge checks are counted there.
TEST(CurveBiRRT, EdgeChecksAreCountedByTheMotionValidator)
{
    const Scenario sc = makeDiskWorld(3);
    PlanRun r = plan(sc, 3);
    ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION);
    const ob::MotionValidatorPtr &mv = r.ss->getSpaceInformation()->getMotionValidator();
    EXPECT_GT(mv->getValidMotionCount(), r.planner->nodeCount() / 2);
    EXPECT_GT(mv->getInvalidMotionCount(), 0u);
}

// OMPL's planners ask the goal isSatisfied(), not distanceGoal(): a state on the region (the goal
// pose, or within the tolerances at any curvature) satisfies it, one beyond a tolerance does not, and
// the OMPL path of a solve ends in it.
TEST(PoseGoalRegion, IsSatisfiedExactlyWithinTheTolerances)
{
    const Scenario sc = openWorldGoalAhead();
    PlanRun r = plan(sc, 1);
    ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION);
    const ob::GoalPtr &goal = r.ss->getProblemDefinition()->getGoal();
    ob::ScopedState<> st(r.ss->getStateSpace());
    const double tp = sc.goal.positionTolerance, th = sc.goal.headingTolerance;
    auto satisfied = [&](double dx, double dtheta, double kappa)
    {
        CurvatureStateSpace::fromNode(
            PathNode{{sc.goal.pose.x + dx, sc.goal.pose.y, sc.goal.pose.theta + dtheta}, kappa, 0.0}, st.get());
        return goal->isSatisfied(st.get());
    };
    EXPECT_TRUE(satisfied(0.0, 0.0, 0.0));
    EXPECT_TRUE(satisfied(0.99 * tp, 0.99 * th, 0.2));
    EXPECT_FALSE(satisfied(1.01 * tp, 0.0, 0.0));
    EXPECT_FALSE(satisfied(0.0, 1.01 * th, 0.0));
    EXPECT_TRUE(goal->isSatisfied(r.ss->getSolutionPath().getStates().back()));
}

// sampleGoal() walks a fixed list: the goal pose first, then curvatures +-i/L kmax, then the same at
// 0.6 tolerances behind and ahead of the goal, no two at one position. Oracle: the tolerances and
// levels written out here.
TEST(PoseGoalRegion, SamplesAFixedListOfDistinctRegionStates)
{
    const Scenario sc = openWorldGoalAhead();
    const auto ss = makeScenarioSetup(sc);
    const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
    PathNode g;
    g.pose = sc.goal.pose;
    const double tp = sc.goal.positionTolerance, kmax = sc.vehicle.maxCurvature;
    PoseGoalRegion region(si, g, tp, sc.goal.headingTolerance);
    ASSERT_EQ(region.maxSampleCount(), 3u * (2u * PoseGoalRegion::DEFAULT_CURVATURE_LEVELS + 1u));
    ob::ScopedState<> st(si->getStateSpace());
    std::vector<PathNode> drawn;
    for (unsigned k = 0; k < region.maxSampleCount(); ++k)
    {
        region.sampleGoal(st.get());
        const PathNode n = CurvatureStateSpace::toNode(st.get());
        EXPECT_TRUE(region.isSatisfied(st.get())) << "sample " << k;
        EXPECT_EQ(n.pose.theta, g.pose.theta);
        // On the goal's heading line, 0, -0.6 or +0.6 tolerances from the goal plus at most 0.2 (each
        // sample at its own position); curvature on a level i/4 kmax.
        const double c = std::cos(g.pose.theta), sn = std::sin(g.pose.theta);
        const double along = (n.pose.x - g.pose.x) * c + (n.pose.y - g.pose.y) * sn;
        const double across = -(n.pose.x - g.pose.x) * sn + (n.pose.y - g.pose.y) * c;
        EXPECT_NEAR(across, 0.0, 1e-12);
        const double a = along / tp;
        EXPECT_TRUE((a > -1e-12 && a < 0.2) || (a > -0.6 - 1e-12 && a < -0.4) || (a > 0.6 - 1e-12 && a < 0.8)) << a;
        const double level = n.kappa / kmax * 4.0;
        EXPECT_NEAR(level, std::round(level), 1e-12);
        EXPECT_LE(std::abs(n.kappa), kmax);
        for (const PathNode &o : drawn)
            EXPECT_GT(std::hypot(o.pose.x - n.pose.x, o.pose.y - n.pose.y), 1e-3) << "sample " << k;
        for (const PathNode &o : drawn)
            EXPECT_FALSE(o.kappa == n.kappa && std::abs(o.pose.x - n.pose.x) < 0.1 * tp) << "sample " << k;
        drawn.push_back(n);
    }
    // The goal pose itself, arriving straight, comes first; the list then starts again.
    EXPECT_EQ(drawn.front().pose.x, g.pose.x);
    EXPECT_EQ(drawn.front().pose.y, g.pose.y);
    EXPECT_EQ(drawn.front().kappa, 0.0);
    region.sampleGoal(st.get());
    EXPECT_EQ(CurvatureStateSpace::toNode(st.get()).kappa, drawn[0].kappa);
    region.sampleGoal(st.get());
    EXPECT_EQ(CurvatureStateSpace::toNode(st.get()).kappa, drawn[1].kappa);
    region.restartSampling();
    region.sampleGoal(st.get());
    EXPECT_EQ(CurvatureStateSpace::toNode(st.get()).kappa, drawn[0].kappa);

    PoseGoalRegion exact(si, g, tp, sc.goal.headingTolerance, 0);
    EXPECT_EQ(exact.maxSampleCount(), 1u);
    exact.sampleGoal(st.get());
    exact.sampleGoal(st.get());
    const PathNode e = CurvatureStateSpace::toNode(st.get());
    EXPECT_EQ(e.pose.x, g.pose.x);
    EXPECT_EQ(e.kappa, 0.0);
    EXPECT_EQ(PoseGoalRegion(si, g, 0.0, sc.goal.headingTolerance).maxSampleCount(), 1u);
    g.kappa = 1.01 * kmax;
    EXPECT_THROW(PoseGoalRegion(si, g, tp, sc.goal.headingTolerance), std::invalid_argument);
}

// Worlds 77 and 104: the goal sits in a pocket that the car can only enter still turning. With the
// goal tree rooted at the goal pose alone (curvature 0) no path was found in 20 s; rooted on the
// region's list, both are solved within the iteration budget.
TEST(CurveBiRRT, PocketedGoalsAreJoinedThroughTheGoalRegion)
{
    for (const unsigned seed : {77u, 104u})
    {
        const Scenario sc = makeDiskWorld(seed);
        const PlanRun r = plan(sc, seed);
        ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION) << "world " << seed;
        checkPath(sc, r.planner->solutionSegments());
    }
}

TEST(CurveBiRRT, ParamsRoundTripAndRejectBadValues)
{
    const Scenario sc = makeDiskWorld(1);
    auto ss = makeScenarioSetup(sc);
    auto p = ss->getPlanner();
    std::map<std::string, std::string> values{{"range", "2.5"},
                                              {"tree_distance_threshold", "6"},
                                              {"gmm_probability", "0.3"},
                                              {"gmm_sigma", "0.7"},
                                              {"eccentricity", "0.6"},
                                              {"connection_radius", "3"},
                                              {"connection_max_angle", "0.8"},
                                              {"connection_guess_factor", "2"},
                                              {"sampling", "random"},
                                              {"seed", "42"}};
    EXPECT_TRUE(p->params().setParams(values));
    for (const auto &kv : values)
        EXPECT_DOUBLE_EQ(
            std::stod(p->params()[kv.first].getValue() == "random" ? "0" : p->params()[kv.first].getValue()),
            kv.second == "random" ? 0.0 : std::stod(kv.second))
            << kv.first;
    EXPECT_EQ(p->params()["sampling"].getValue(), "random");
    EXPECT_FALSE(p->params().setParams({{"sampling", "bogus"}}));
    EXPECT_FALSE(p->params().setParams({{"eccentricity", "1.5"}}));
    EXPECT_EQ(p->params()["sampling"].getValue(), "random");
}

// OMPL's own conversion wraps "-1" to 4294967295 and truncates "4.7" to 4 and reports success; the
// planner's whole-number parameters reject anything but a whole number in range, and the connection
// parameters values at which no pair is ever connectable.
TEST(CurveBiRRT, WholeNumberAndConnectionParamsRejectValuesThatWouldMisbehave)
{
    const Scenario sc = makeDiskWorld(1);
    auto ss = makeScenarioSetup(sc);
    auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    ob::ParamSet &params = planner->params();
    for (const char *name : {"seed", "ellipse_growth_iterations", "gmm_stall_iterations"})
    {
        ASSERT_TRUE(params.hasParam(name));
        EXPECT_TRUE(params.setParam(name, "7")) << name;
        EXPECT_EQ(params[name].getValue(), "7") << name;
        EXPECT_TRUE(params.setParam(name, " 12 ")) << name;
        EXPECT_EQ(params[name].getValue(), "12") << name;
        for (const char *bad : {"-1", "-5", "4.7", "1.5", "abc", "", "99999999999", "4294967296", "1e3", "0x10"})
        {
            EXPECT_FALSE(params.setParam(name, bad)) << name << " = '" << bad << "'";
            EXPECT_EQ(params[name].getValue(), "12") << name << " after '" << bad << "'";
        }
        EXPECT_FALSE(params[name].getRangeSuggestion().empty()) << name;
    }
    EXPECT_TRUE(params.setParam("seed", "4294967295"));
    EXPECT_EQ(planner->getSeed(), 4294967295u);
    EXPECT_FALSE(params.setParam("connection_max_angle", "0"));
    EXPECT_FALSE(params.setParam("connection_radius", "1e-6"));
    EXPECT_TRUE(params.setParam("connection_max_angle", "0.05"));
    EXPECT_TRUE(params.setParam("connection_radius", "0.1"));
    EXPECT_FALSE(params.setParam("connection_guess_factor", "-1"));
    EXPECT_TRUE(params.setParam("connection_guess_factor", "0"));
}

namespace
{
    /** Pairs (of 20 000 seeded ones) the solver joins feasibly, and of those the guess filter rejects. */
    struct GuessFilterCount
    {
        int feasible{0};
        int rejected{0};
        int rejectedFeasible{0};
    };

    /**
     * Random pairs as connections meet them: the target 0.5-22 m away within 1 rad of bearing, a heading
     * change within 1 rad, both curvatures table levels (0, +-kmax/2, +-kmax); every pair solved (brute force).
     */
    GuessFilterCount countGuessFilter(const TreeConnector &connector, const CurvatureStateSpace &space)
    {
        const double kmax = space.vehicle().maxCurvature;
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> distance(0.5, 22.0), angle(-1.0, 1.0);
        std::uniform_int_distribution<int> level(-2, 2);
        GuessFilterCount count;
        for (int i = 0; i < 20000; ++i)
        {
            const double d = distance(rng), bearing = angle(rng), turn = angle(rng);
            PathNode from, to;
            from.kappa = 0.5 * kmax * level(rng);
            to.kappa = 0.5 * kmax * level(rng);
            to.pose = Pose2{d * std::cos(bearing), d * std::sin(bearing), turn};
            const bool feasible = space.connect(from, to).feasible();
            const bool rejected = !connector.guessWithinLimits(from.kappa, to.kappa, to.pose);
            count.feasible += feasible;
            count.rejected += rejected;
            count.rejectedFeasible += feasible && rejected;
        }
        return count;
    }
} // namespace

// The connection guess filter (connection_guess_factor, default 1.5) skips the solve of pairs whose solver
// guess is far over a limit: none of them has a feasible curve, and most pairs are skipped. Control: at a
// factor of 0.8 pairs with a feasible curve are skipped too.
TEST(TreeConnector, GuessFilterSkipsOnlyPairsWithoutAFeasibleCurve)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    auto ss = makeScenarioSetup(makeDiskWorld(1));
    auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    ss->setup();
    const auto &space = *ss->getStateSpace()->as<CurvatureStateSpace>();
    const TreeConnector connector(*planner);
    ASSERT_EQ(planner->getConnectionGuessFactor(), 1.5);
    const GuessFilterCount standard = countGuessFilter(connector, space);
    EXPECT_GT(standard.feasible, 1000);
    EXPECT_GT(standard.rejected, 5000);
    EXPECT_EQ(standard.rejectedFeasible, 0);

    planner->setConnectionGuessFactor(0.8);
    EXPECT_GT(countGuessFilter(connector, space).rejectedFeasible, 0);
    planner->setConnectionGuessFactor(0.0); // off: every pair is solved
    EXPECT_EQ(countGuessFilter(connector, space).rejected, 0);
}

// A table file that cannot be written (or read) is reported as an ompl::Exception from setup(), which an
// application that plans with OMPL catches, not as another exception type from the first solve().
TEST(CurveBiRRT, UnusableTableFileIsAnOmplException)
{
    const Scenario sc = makeDiskWorld(1);
    auto ss = makeScenarioSetup(sc);
    auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    ASSERT_TRUE(planner->params().setParam("table_file", "/nonexistent-dir-of-lastmile/table.bin"));
    EXPECT_THROW(ss->setup(), ompl::Exception);
}

// Parameters changed between two solves (without clear()) take effect in the second: the eccentricity
// rebuilds the sampling ellipse. Oracle: EllipseSampler::contains on the first ellipse.
TEST(CurveBiRRT, EccentricityChangedBetweenSolvesTakesEffect)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scenario sc = walledInGoal({-60.0, -60.0, 60.0, 60.0});
    auto ss = makeScenarioSetup(sc);
    auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    planner->setSeed(4);
    planner->setEllipseGrowthIterations(0);
    planner->setEccentricity(0.95); // semi-major axis max(4.5 / 0.95, 2 L) = 8 m
    // Each solve ends after a number of samples (fewer than CurveBiRRT::MAX_KEPT_SAMPLES, so all are kept).
    auto until = [&](std::size_t samples)
    { return ob::PlannerTerminationCondition([&planner, samples] { return planner->sampleCount() >= samples; }); };
    ASSERT_EQ(ss->solve(until(30000)), ob::PlannerStatus::TIMEOUT);
    const EllipseSampler first({0.0, 0.0}, {9.0, 0.0}, 0.95, 8.0);
    const std::size_t before = planner->sampleCount();
    for (const CurveBiRRT::Sample &s : planner->samples())
        ASSERT_TRUE(s.fromMixture || first.contains(s.point));
    planner->setEccentricity(0.2); // semi-major axis 22.5 m
    ASSERT_EQ(ss->solve(until(60000)), ob::PlannerStatus::TIMEOUT);
    const std::vector<CurveBiRRT::Sample> all = planner->samples();
    ASSERT_GT(all.size(), before);
    std::size_t outside = 0;
    for (std::size_t i = before; i < all.size(); ++i)
        outside += !all[i].fromMixture && !first.contains(all[i].point) ? 1 : 0;
    EXPECT_GT(outside, 10u) << "of " << all.size() - before << " samples of the second solve";
}

// A long solve keeps a bounded, evenly thinned subset of its samples (a 30 s solve in a world where
// nothing can grow used to keep 22 million, 0.7 GB). Oracle: the same seed stopped before any thinning;
// after two thinnings the kept samples are exactly its samples at multiples of 4.
TEST(CurveBiRRT, LongSolveKeepsAnEvenlyThinnedBoundedSetOfSamples)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Scenario sc = makeDiskWorld(1);
    sc.staticObstacles.clear();
    sc.bounds = {-2.05, -0.95, 2.05, 0.95}; // 5 cm around the 4 x 1.8 m car: no curve of the table fits
    sc.start.pose = {0.0, 0.0, 0.0};
    sc.goal.pose = {0.0, 0.0, M_PI - 1e-9}; // turned round in place: valid, unreachable
    auto solveUntil = [&](std::size_t samples)
    {
        auto ss = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(11);
        ss->solve(ob::PlannerTerminationCondition([&] { return planner->sampleCount() >= samples; }));
        return planner;
    };
    const auto full = solveUntil(CurveBiRRT::MAX_KEPT_SAMPLES - 1000);
    const std::vector<CurveBiRRT::Sample> reference = full->samples();
    ASSERT_EQ(reference.size(), full->sampleCount()); // nothing thinned yet

    const auto longer = solveUntil(2 * CurveBiRRT::MAX_KEPT_SAMPLES + 10000); // thinned at 100 000 and 200 000
    EXPECT_GE(longer->sampleCount(), 2 * CurveBiRRT::MAX_KEPT_SAMPLES + 10000);
    const std::vector<CurveBiRRT::Sample> kept = longer->samples();
    EXPECT_LT(kept.size(), CurveBiRRT::MAX_KEPT_SAMPLES);
    EXPECT_EQ(kept.size(), (longer->sampleCount() + 3) / 4);
    for (std::size_t j = 0; 4 * j < reference.size(); ++j)
    {
        ASSERT_EQ(kept[j].point, reference[4 * j].point) << "kept sample " << j;
        ASSERT_EQ(kept[j].fromMixture, reference[4 * j].fromMixture) << "kept sample " << j;
    }
}

// A second solve() without clear() adds a second solution (as RRTConnect does); the planner data holds
// the links of both, not only the last one.
TEST(CurveBiRRT, PlannerDataHoldsTheLinkOfEverySolution)
{
    const Scenario sc = openWorldGoalAhead();
    PlanRun r = plan(sc, 2);
    ASSERT_TRUE(r.status == ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(r.ss->solve(afterIterations(r.planner, r.planner->iterationCount() + ITERATION_BUDGET)),
              ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(r.ss->getProblemDefinition()->getSolutionCount(), 2u);
    ob::PlannerData data(r.ss->getSpaceInformation());
    r.planner->getPlannerData(data);
    std::size_t crossEdges = 0;
    for (unsigned i = 0; i < data.numVertices(); ++i)
    {
        std::vector<unsigned> out;
        data.getEdges(i, out);
        for (unsigned j : out)
            crossEdges += data.getVertex(i).getTag() != data.getVertex(j).getTag() ? 1 : 0;
    }
    EXPECT_EQ(crossEdges, 2u);
}

TEST(CurveBiRRT, PlannerDataHasBothTreesAndProgressProperties)
{
    const Scenario sc = openWorldGoalAhead();
    PlanRun r = plan(sc, 2);
    ob::PlannerData data(r.ss->getSpaceInformation());
    r.planner->getPlannerData(data);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 1u);
    int tags[3] = {0, 0, 0};
    for (unsigned i = 0; i < data.numVertices(); ++i)
        tags[data.getVertex(i).getTag()]++;
    EXPECT_GT(tags[1], 0);
    EXPECT_GT(tags[2], 0);
    const auto &props = r.planner->getPlannerProgressProperties();
    EXPECT_EQ(props.count("iterations INTEGER"), 1u);
    EXPECT_EQ(std::stoul(props.at("nodes INTEGER")()), r.planner->nodeCount());
    r.planner->clear();
    EXPECT_EQ(r.planner->nodeCount(), 0u);
    EXPECT_TRUE(r.planner->samples().empty());
}

TEST(CurveBiRRT, EllipseSamplesLieWhereTheMiddleCircleFits)
{
    // Oracle: exact point-to-disk distance. A sample is redrawn (up to 50 times) when it is out of bounds
    // or the car's middle circle would overlap a disk; about half of the ellipse is out of bounds or
    // blocked here, so 50 failed draws in a row have probability ~1e-15 per sample: a blocked ellipse
    // sample means the rejection is not working.
    const double radius = CircleFootprint(4.0, 1.8).radius();
    std::size_t checked = 0;
    for (unsigned seed = 1; seed <= 5; ++seed)
    {
        const Scenario sc = makeDiskWorld(seed);
        const PlanRun r = plan(sc, seed, ITERATION_BUDGET, "random");
        for (const CurveBiRRT::Sample &s : r.planner->samples())
        {
            ASSERT_FALSE(s.fromMixture);
            for (const StaticObstacle &o : sc.staticObstacles)
            {
                const auto &d = std::get<DiskObstacle>(o);
                EXPECT_GE((s.point - d.centre).norm(), d.radius + radius)
                    << "seed " << seed << ", sample " << s.point.transpose();
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 50U);
}

TEST(CurveBiRRT, SamplingEllipseGrowsToTheBoundsWhenTheTreesStall)
{
    // Start and goal 9 m apart in a large empty world, the goal walled in: the initial ellipse (semi-major
    // axis max(c / e, 2 L) = 8 m) would be sampled forever; with growth every 100 iterations the samples
    // must reach far outside it. Oracle: EllipseSampler::contains on the initial ellipse.
    const Scenario sc = walledInGoal({-60.0, -60.0, 60.0, 60.0});
    const EllipseSampler initial({0.0, 0.0}, {9.0, 0.0}, 0.6, 8.0);
    for (const unsigned growth : {0U, 100U})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        auto ss = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(3);
        ASSERT_TRUE(planner->params().setParam("ellipse_growth_iterations", std::to_string(growth)));
        EXPECT_EQ(planner->getEllipseGrowthIterations(), growth);
        ASSERT_EQ(ss->solve(afterIterations(planner, 3000)), ob::PlannerStatus::TIMEOUT);
        std::size_t outside = 0, farOutside = 0;
        for (const CurveBiRRT::Sample &s : planner->samples())
            if (!s.fromMixture && !initial.contains(s.point))
            {
                ++outside;
                farOutside += s.point.norm() > 30.0 ? 1 : 0;
            }
        if (growth == 0)
            EXPECT_EQ(outside, 0U) << "the paper's fixed ellipse";
        else
            EXPECT_GT(farOutside, 10U) << "of " << planner->samples().size() << " samples";
    }
}

TEST(CurveBiRRT, MixtureProbabilityHalvesOncePerStallAndIsRestoredByClear)
{
    // The goal walled in 9 m from the start: the trees come within d_th (20 m here) of each other
    // across the wall and then stop getting closer. With gmm_stall_iterations = 100 the mixture's probability must end
    // below p_th, at p_th / 2^k; with 0 it stays p_th; clear() restores it.
    const Scenario sc = walledInGoal({-20.0, -20.0, 30.0, 20.0});
    for (const unsigned stall : {0U, 100U})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        auto ss = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(5);
        ASSERT_TRUE(planner->params().setParam("gmm_stall_iterations", std::to_string(stall)));
        planner->setTreeDistanceThreshold(20.0); // the walls keep the trees ~8 m apart
        EXPECT_EQ(planner->getMixtureStallIterations(), stall);
        const double p = planner->getMixtureProbability();
        const ob::PlannerTerminationCondition iterations([&] { return planner->iterationCount() >= 4000; });
        ASSERT_EQ(ss->solve(iterations), ob::PlannerStatus::TIMEOUT);
        ASSERT_LT(planner->treeDistance(), planner->getTreeDistanceThreshold()) << "the mixture was never in use";
        const double effective = planner->effectiveMixtureProbability();
        if (stall == 0)
            EXPECT_EQ(effective, p);
        else
        {
            ASSERT_LT(effective, p);
            const double k = std::log2(p / effective);
            EXPECT_EQ(k, std::round(k)) << "p_th / " << p / effective;
        }
        planner->clear();
        EXPECT_EQ(planner->effectiveMixtureProbability(), p);
    }
}

// Duplicate pruning (duplicate_distance, duplicate_angle): no table step (extension or steering step)
// ends within the tolerances of an earlier node of its tree. The trees are kept more than a connection's
// reach apart (a full-height wall between the start's side and the walled-in goal), so every non-root
// node is such a step. Without pruning the boxed-in goal tree piles up near-copies (the test can fail).
TEST(CurveBiRRT, DuplicatePruningAddsNoTableStepNearAnEarlierNodeOfItsTree)
{
    Scenario sc = makeDiskWorld(1);
    sc.staticObstacles.clear();
    sc.bounds = {-40.0, -10.0, 30.0, 10.0};
    sc.start.pose = {-30.0, 0.0, 0.0};
    sc.goal.pose = {15.0, 0.0, 0.0};
    // A full-height wall at x = -10 and the goal in a box 18 m x 14 m inside (x 6..24, y -7..7).
    const double walls[5][4] = {{-10, -10, -9, 10}, {5, -8, 6, 8}, {24, -8, 25, 8}, {5, 7, 25, 8}, {5, -8, 25, -7}};
    for (const auto &w : walls)
    {
        PolygonObstacle wall;
        wall.vertices = {{w[0], w[1]}, {w[2], w[1]}, {w[2], w[3]}, {w[0], w[3]}};
        sc.staticObstacles.emplace_back(std::move(wall));
    }
    for (const double distance : {0.3, 0.0})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        auto ss = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(3);
        ASSERT_TRUE(planner->params().setParam("duplicate_distance", std::to_string(distance)));
        const double angle = planner->getDuplicateAngle();
        const ob::PlannerTerminationCondition iterations([&] { return planner->iterationCount() >= 3000; });
        ASSERT_EQ(ss->solve(iterations), ob::PlannerStatus::TIMEOUT);
        ob::PlannerData data(ss->getSpaceInformation());
        planner->getPlannerData(data);
        // Vertices come in creation order per tree; roots are start or goal vertices.
        std::vector<PathNode> nodes;
        std::vector<int> tags;
        int pairs = 0, near = 0;
        for (unsigned i = 0; i < data.numVertices(); ++i)
        {
            const ob::PlannerDataVertex &v = data.getVertex(i);
            const PathNode n = CurvatureStateSpace::toNode(v.getState());
            const bool root = data.isStartVertex(i) || data.isGoalVertex(i);
            for (std::size_t j = 0; j < nodes.size() && !root; ++j)
            {
                if (tags[j] != v.getTag())
                    continue;
                ++pairs;
                if (std::hypot(n.pose.x - nodes[j].pose.x, n.pose.y - nodes[j].pose.y) < 0.3 &&
                    std::abs(angleDifference(n.pose.theta, nodes[j].pose.theta)) < angle &&
                    std::abs(n.kappa - nodes[j].kappa) < 1e-9)
                    ++near;
            }
            nodes.push_back(n);
            tags.push_back(v.getTag());
        }
        ASSERT_GT(pairs, 1000) << "too few nodes to tell";
        if (distance > 0.0)
            EXPECT_EQ(near, 0);
        else
            EXPECT_GT(near, 0) << "without pruning the walled-in goal tree should repeat itself";
        EXPECT_GT(planner->treeDistance(), 11.0) << "connections would add nodes that are not table steps";
    }
    auto ss = makeScenarioSetup(sc);
    auto &params = ss->getPlanner()->params();
    EXPECT_FALSE(params.setParam("duplicate_distance", "-0.1"));
    EXPECT_FALSE(params.setParam("duplicate_angle", "0"));
    EXPECT_FALSE(params.setParam("duplicate_angle", "3.5"));
    EXPECT_TRUE(params.setParam("duplicate_angle", "0.2"));
    EXPECT_EQ(params["duplicate_angle"].getValue(), "0.2");
}
