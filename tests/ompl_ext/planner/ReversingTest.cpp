// CurveBiRRT with reversing on problems a forward-only car cannot solve: a three-point turn in a dead-end
// street narrower than a forward U-turn needs, and reversing into a parking bay. Solves are bounded by
// iterations and seeded; every returned path is checked densely by the checks written here.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include "lastmile/core/GeneratedParking.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/objectives/ReversingLengthObjective.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    constexpr unsigned long ITERATIONS = 20000;
    /** Iterations of an anytime solve (first solution and improvement together). */
    constexpr unsigned long ANYTIME_ITERATIONS = 6000;
    /** Spacing of the dense checks, m. */
    constexpr double STEP = 0.05;

    PolygonObstacle box(double x0, double y0, double x1, double y1)
    {
        return PolygonObstacle{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
    }

    VehicleParams reversingCar()
    {
        VehicleParams v;
        v.maxCurvatureRate = 0.5;
        v.maxReverseSpeed = 1.0;
        return v;
    }

    /**
     * A street 8 m wide closed at both ends (the bounds are the street): the car faces the dead end at
     * x = 30 and must leave facing the other way. A forward turn from heading 0 to heading pi with
     * |kappa| <= kmax moves the centre sideways by at least 2/kmax = 8 m (while the heading is in (0, pi),
     * dy = sin(theta) ds >= sin(theta) |dtheta| / kmax, which integrates to 2/kmax), and at both ends of the
     * turn the car lies along the street, taking its width: 2/kmax + width = 9.8 m > 8 m. With the goal's
     * heading tolerance of 0.1 the bound is (1 + cos 0.1)/kmax + width > 9.7 m. No forward path exists.
     */
    Scenario deadEndStreet()
    {
        Scenario sc;
        sc.name = "dead_end";
        sc.bounds = {0.0, 0.0, 30.0, 8.0};
        sc.vehicle = reversingCar();
        sc.start.pose = {22.0, 4.0, 0.0};
        sc.goal.pose = {12.0, 4.0, M_PI};
        sc.goal.positionTolerance = 0.5;
        sc.goal.headingTolerance = 0.1;
        return sc;
    }

    /**
     * A lane y in [0, 6] with a bay 2.8 m wide and 5.6 m deep below it; the goal is in the bay facing out
     * (+y). A forward path ends moving +y inside the bay, so it came from lower in the bay: the bay's end is
     * 0.6 m behind the goal car's rear, shorter than any turn into the bay. Only reversing in parks there.
     */
    Scenario reverseInBay()
    {
        Scenario sc;
        sc.name = "bay";
        sc.bounds = {0.0, -6.0, 30.0, 6.0};
        sc.vehicle = reversingCar();
        sc.staticObstacles.emplace_back(box(-1.0, -7.0, 14.6, 0.0));
        sc.staticObstacles.emplace_back(box(17.4, -7.0, 31.0, 0.0));
        sc.staticObstacles.emplace_back(box(14.6, -7.0, 17.4, -5.6));
        sc.start.pose = {5.0, 3.0, 0.0};
        sc.goal.pose = {16.0, -3.0, M_PI / 2.0};
        sc.goal.positionTolerance = 0.5;
        sc.goal.headingTolerance = 0.1;
        return sc;
    }

    struct PlanRun
    {
        bool solved{false};
        std::vector<CurveSegment> segments;
        double bestCost{0.0};
        std::vector<CurveSegment> firstSegments;
    };

    PlanRun solve(const Scenario &sc, unsigned seed, bool reverse, unsigned long iterations = ITERATIONS,
                  bool anytime = false, std::optional<double> turnProbability = std::nullopt)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        const auto ss = makeScenarioSetup(sc);
        const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(seed);
        planner->setReverse(reverse);
        if (turnProbability)
            planner->setTurnProbability(*turnProbability);
        if (anytime)
            planner->setImprovementTime(std::numeric_limits<double>::infinity());
        ss->setup();
        PlanRun run;
        run.solved =
            ss->solve(ob::PlannerTerminationCondition([&] { return planner->iterationCount() >= iterations; })) ==
            ob::PlannerStatus::EXACT_SOLUTION;
        run.segments = planner->solutionSegments();
        run.bestCost = planner->bestCost();
        run.firstSegments = planner->firstSolutionSegments();
        return run;
    }

    /** The cusps of \e segs: the junctions where the direction changes. */
    std::vector<PathNode> cusps(const std::vector<CurveSegment> &segs)
    {
        std::vector<PathNode> out;
        for (std::size_t i = 1; i < segs.size(); ++i)
            if (segs[i].start.reverse != segs[i - 1].start.reverse)
                out.push_back(segs[i].start);
        return out;
    }

    int cuspCount(const std::vector<CurveSegment> &segs)
    {
        return static_cast<int>(cusps(segs).size());
    }

    /**
     * The dense checks of a path driven either way, every STEP along each edge: the exact car rectangle
     * free and inside the bounds; each step moves along +-(cos theta, sin theta) as its edge's direction
     * says and turns by +-kappa ds (so the direction changes only at the edges' junctions, the nodes);
     * |kappa| and |dkappa| per step within the limits, at cusps too; junctions continuous in pose and
     * curvature; starts at the start, ends in the goal region.
     */
    std::string pathViolation(const Scenario &sc, const std::vector<CurveSegment> &segs)
    {
        if (segs.empty())
            return "empty path";
        const VehicleParams &v = sc.vehicle;
        std::ostringstream why;
        PathNode previous = segs.front().at(0.0);
        for (std::size_t k = 0; k < segs.size() && why.str().empty(); ++k)
        {
            const CurveSegment &seg = segs[k];
            if (k > 0)
            {
                const PathNode e = segs[k - 1].end();
                if (std::hypot(e.pose.x - seg.start.pose.x, e.pose.y - seg.start.pose.y) > 1e-6 ||
                    std::abs(angleDifference(e.pose.theta, seg.start.pose.theta)) > 1e-6 ||
                    std::abs(e.kappa - seg.start.kappa) > 1e-6)
                    why << "discontinuous junction before edge " << k;
            }
            const double sign = seg.start.reverse ? -1.0 : 1.0;
            const int n = std::max(1, static_cast<int>(std::ceil(seg.curve.length() / STEP)));
            const double ds = seg.curve.length() / n;
            for (int i = 0; i <= n && why.str().empty(); ++i)
            {
                const PathNode p = seg.at(seg.curve.length() * i / n);
                if (rectangleHitsStaticObstacle(p.pose, sc))
                    why << "collision in edge " << k;
                else if (!rectangleInsideBounds(orientedRectangle(p.pose, v.length, v.width), sc.bounds))
                    why << "out of bounds in edge " << k;
                else if (std::abs(p.kappa) > v.maxCurvature * (1 + 1e-6))
                    why << "|kappa| above the limit in edge " << k;
                else if (std::abs(p.kappa - previous.kappa) >
                         v.maxCurvatureRate * (i > 0 ? ds : 0.0) * (1 + 1e-6) + 1e-9)
                    why << "curvature rate above the limit in edge " << k;
                else if (i > 0)
                {
                    // The step's middle: the chord is ds (cos, sin) of its heading up to ds^3 kappa^2 / 24, and
                    // Simpson's rule integrates the cubic curvature exactly: dtheta = +-(k0 + 4 km + k1) ds / 6.
                    const PathNode m = seg.at(seg.curve.length() * (i - 0.5) / n);
                    const double ex = previous.pose.x + sign * ds * std::cos(m.pose.theta);
                    const double ey = previous.pose.y + sign * ds * std::sin(m.pose.theta);
                    const double turn = sign * (previous.kappa + 4.0 * m.kappa + p.kappa) * ds / 6.0;
                    if (std::hypot(p.pose.x - ex, p.pose.y - ey) > 1e-5)
                        why << "position step against the direction flag in edge " << k;
                    else if (std::abs(angleDifference(p.pose.theta, previous.pose.theta) - turn) > 1e-9)
                        why << "heading step against the curvature in edge " << k;
                }
                previous = p;
            }
        }
        if (!why.str().empty())
            return why.str();
        const PathNode first = segs.front().at(0.0);
        if (std::hypot(first.pose.x - sc.start.pose.x, first.pose.y - sc.start.pose.y) > 1e-9 ||
            std::abs(angleDifference(first.pose.theta, sc.start.pose.theta)) > 1e-9)
            return "does not start at the start";
        const Pose2 end = segs.back().end().pose;
        if (std::hypot(end.x - sc.goal.pose.x, end.y - sc.goal.pose.y) > sc.goal.positionTolerance ||
            std::abs(angleDifference(end.theta, sc.goal.pose.theta)) > sc.goal.headingTolerance)
            return "does not end in the goal region";
        return "";
    }

    /** The solved runs with reversing of seeds 1..\e seeds, each path checked by pathViolation(). */
    std::vector<PlanRun> checkedSolvedRuns(const Scenario &sc, unsigned seeds)
    {
        std::vector<PlanRun> runs;
        for (unsigned seed = 1; seed <= seeds; ++seed)
        {
            PlanRun run = solve(sc, seed, true);
            if (!run.solved)
                continue;
            EXPECT_EQ(pathViolation(sc, run.segments), "") << sc.name << ", seed " << seed;
            runs.push_back(std::move(run));
        }
        return runs;
    }
} // namespace

// Reversing off on the dead-end street: no path (no forward path exists, see deadEndStreet()).
TEST(Reversing, DeadEndStreetHasNoForwardPath)
{
    for (unsigned seed : {1u, 2u})
        EXPECT_FALSE(solve(deadEndStreet(), seed, false, 5000).solved) << "seed " << seed;
}

TEST(Reversing, DeadEndStreetIsSolvedWithATurnInSeveralMoves)
{
    const Scenario sc = deadEndStreet();
    const std::vector<PlanRun> runs = checkedSolvedRuns(sc, 5);
    EXPECT_GE(runs.size(), 4u);
    for (const PlanRun &run : runs)
    {
        EXPECT_GE(cuspCount(run.segments), 1);
        EXPECT_NEAR(run.bestCost, ReversingLengthObjective::routeCost(run.segments, ReversingCosts{}), 1e-9);
    }
}

TEST(Reversing, BayIsReachedOnlyByReversingIn)
{
    const Scenario sc = reverseInBay();
    EXPECT_FALSE(solve(sc, 1, false, 5000).solved);
    const std::vector<PlanRun> runs = checkedSolvedRuns(sc, 5);
    EXPECT_GE(runs.size(), 4u);
    for (const PlanRun &run : runs)
        EXPECT_TRUE(run.segments.back().start.reverse) << "enters the bay backwards";
}

// A dead end this car turns round in only with many cusps: makeParkingWorld(23), a generated dead end
// 7.2 m wide, and the shipped three-point turn (8 m), with the benchmark worlds' curvature rate 0.15 1/m^2.
// Each move across the street turns the car by a few tenths of a radian (a cusp keeps the curvature, so
// each move starts and ends nearly straight). The turning steps reach the turned headings: every seed
// solves within the iteration bound, each path checked densely. The control: without turning steps
// (turn_probability 0) the trees keep to their own halves of the headings, and seeds 1 and 2 join
// neither world within half that bound (measured: no seed joins the generated dead end within 10 000
// iterations; the three-point turn's seeds 1, 3, 4, 5 and 7 join after 3 000-9 600, with turning steps
// every seed within 500).
TEST(Reversing, NarrowDeadEndsAreTurnedRoundWithTurningSteps)
{
    constexpr unsigned SEEDS = 8;
    constexpr unsigned long TURN_ITERATIONS = 10000;
    constexpr unsigned long CONTROL_ITERATIONS = TURN_ITERATIONS / 2;
    const Scenario worlds[] = {makeParkingWorld(23),
                               loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/three_point_turn.json")};
    for (const Scenario &sc : worlds)
    {
        ASSERT_LT(sc.bounds.ymax - sc.bounds.ymin, 2.0 / sc.vehicle.maxCurvature + sc.vehicle.width) << sc.name;
        for (unsigned seed = 1; seed <= SEEDS; ++seed)
        {
            const PlanRun run = solve(sc, seed, true, TURN_ITERATIONS);
            ASSERT_TRUE(run.solved) << sc.name << ", seed " << seed;
            EXPECT_EQ(pathViolation(sc, run.segments), "") << sc.name << ", seed " << seed;
            EXPECT_GE(cuspCount(run.segments), 2) << sc.name << ", seed " << seed;
        }
        for (unsigned seed = 1; seed <= 2; ++seed)
            EXPECT_FALSE(solve(sc, seed, true, CONTROL_ITERATIONS, false, 0.0).solved)
                << sc.name << ", seed " << seed << ", without turning steps";
    }
}

// Turning steps are a reversing feature: with reversing off the same seeds give the same paths whatever
// turn_probability is (the planner then draws nothing for it). The parameter is declared and checked.
TEST(Reversing, TurnProbabilityLeavesForwardPlanningAlone)
{
    Scenario sc = reverseInBay();
    sc.goal.pose = {25.0, 3.0, 0.0}; // reachable forward
    for (unsigned seed = 1; seed <= 3; ++seed)
    {
        const PlanRun a = solve(sc, seed, false, ITERATIONS, false, 0.0);
        const PlanRun b = solve(sc, seed, false, ITERATIONS, false, 1.0);
        ASSERT_TRUE(a.solved) << "seed " << seed;
        ASSERT_EQ(a.segments.size(), b.segments.size()) << "seed " << seed;
        for (std::size_t i = 0; i < a.segments.size(); ++i)
        {
            EXPECT_EQ(a.segments[i].start.pose.x, b.segments[i].start.pose.x);
            EXPECT_EQ(a.segments[i].start.pose.y, b.segments[i].start.pose.y);
            EXPECT_EQ(a.segments[i].curve.length(), b.segments[i].curve.length());
        }
    }
    // Control: with reversing on, turn_probability changes the search.
    const Scenario deadEnd = makeParkingWorld(23);
    EXPECT_NE(totalLength(solve(deadEnd, 1, true, ITERATIONS, false, 0.3).segments),
              totalLength(solve(deadEnd, 1, true, ITERATIONS, false, 0.9).segments));
    const auto ss = makeScenarioSetup(deadEnd);
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    EXPECT_TRUE(planner->params().setParam("turn_probability", "0.5"));
    EXPECT_EQ(planner->getTurnProbability(), 0.5);
    EXPECT_THROW(planner->setTurnProbability(1.5), std::invalid_argument);
    EXPECT_THROW(planner->setTurnProbability(std::nan("")), std::invalid_argument);
    EXPECT_EQ(planner->getTurnProbability(), 0.5);
}

// The whole pipeline on a hand-built scenario with max_reverse_speed > 0: the setup turns reversing on; the
// shortcut and the optimiser work on each stretch of one direction, and the shortcut across cusps drives out
// the cusps the route does not need. So the route gets cheaper (reversed metres and cusps priced as the
// planner prices them), no cusp is added, and the dense check holds (the direction changes only at
// junctions, continuous in pose and curvature there: the car does not steer while standing).
TEST(Reversing, PlanScenarioDrivesOutCuspsOnlyWhereTheRouteGetsCheaper)
{
    const Scenario sc = deadEndStreet();
    ScenarioPlanningOptions options = defaultQualityOptions(0.0);
    options.seed = 3;
    const auto stopAfterChecks = []
    {
        auto calls = std::make_shared<unsigned long>(0);
        return ob::PlannerTerminationCondition([calls] { return ++*calls > 200000; });
    };
    const ScenarioPlan plan = planScenario(sc, stopAfterChecks, options);
    ASSERT_TRUE(plan.solved());
    EXPECT_TRUE(plan.planner->getReverse());
    const std::vector<CurveSegment> &raw = plan.planner->solutionSegments();
    const std::vector<PathNode> before = cusps(raw);
    const std::vector<PathNode> after = cusps(plan.segments);
    const ReversingCosts costs{plan.planner->getReverseWeight(), plan.planner->getCuspPenalty()};
    EXPECT_LT(ReversingLengthObjective::routeCost(plan.segments, costs),
              ReversingLengthObjective::routeCost(raw, costs) - 1e-6);
    ASSERT_GE(before.size(), 1u);
    EXPECT_GE(after.size(), 1u); // a dead end needs at least one
    EXPECT_LE(after.size(), before.size());
    EXPECT_EQ(pathViolation(sc, plan.segments), "");
}

// The reversing parameters are declared and checked: a reversed metre costs at least a forward one.
TEST(Reversing, CostParametersAreDeclaredAndChecked)
{
    const auto ss = makeScenarioSetup(deadEndStreet());
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    EXPECT_TRUE(planner->getReverse()); // max_reverse_speed > 0
    EXPECT_TRUE(planner->params().setParam("reverse_weight", "3"));
    EXPECT_TRUE(planner->params().setParam("cusp_penalty", "7.5"));
    EXPECT_EQ(planner->getReverseWeight(), 3.0);
    EXPECT_EQ(planner->getCuspPenalty(), 7.5);
    EXPECT_THROW(planner->setReverseWeight(0.5), std::invalid_argument);
    EXPECT_THROW(planner->setCuspPenalty(-1.0), std::invalid_argument);
    EXPECT_EQ(planner->getReverseWeight(), 3.0);
    EXPECT_TRUE(planner->params().setParam("reverse", "0"));
    EXPECT_FALSE(planner->getReverse());
    Scenario forwardOnly = deadEndStreet();
    forwardOnly.vehicle.maxReverseSpeed = 0.0;
    const auto plain = std::dynamic_pointer_cast<CurveBiRRT>(makeScenarioSetup(forwardOnly)->getPlanner());
    EXPECT_FALSE(plain->getReverse());
}

// With reversing, the OMPL path of the solution passes PathGeometric::check(): the space and the motion
// validator follow the reversed edges (in the default mode the same path has motions no forward curve joins).
TEST(Reversing, SolutionPathPassesOmplChecks)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto ss = makeScenarioSetup(deadEndStreet());
    const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
    planner->setSeed(2);
    ss->setup();
    ASSERT_EQ(ss->solve(ob::PlannerTerminationCondition([&] { return planner->iterationCount() >= ITERATIONS; })),
              ob::PlannerStatus::EXACT_SOLUTION);
    ompl::geometric::PathGeometric path = ss->getSolutionPath();
    EXPECT_TRUE(path.check());
    EXPECT_NEAR(path.length(), totalLength(planner->solutionSegments()), 1e-6);
    auto *space = ss->getStateSpace()->as<CurvatureStateSpace>();
    space->setReversing(false);
    EXPECT_FALSE(path.check());
}

// Anytime mode with reversing: the route kept is never worse by the reversing cost than the first one
// (the first is a candidate), and it stays valid.
TEST(Reversing, AnytimeModeKeepsTheCheapestRoute)
{
    const Scenario sc = deadEndStreet();
    double firstSum = 0.0, bestSum = 0.0;
    int firstCusps = 0, bestCusps = 0, solved = 0;
    for (unsigned seed = 1; seed <= 5; ++seed)
    {
        const PlanRun run = solve(sc, seed, true, ANYTIME_ITERATIONS, true);
        if (!run.solved)
            continue;
        ++solved;
        const double first = ReversingLengthObjective::routeCost(run.firstSegments, ReversingCosts{});
        EXPECT_NEAR(run.bestCost, ReversingLengthObjective::routeCost(run.segments, ReversingCosts{}), 1e-9);
        EXPECT_LE(run.bestCost, first + 1e-9) << "seed " << seed;
        EXPECT_EQ(pathViolation(sc, run.segments), "") << "seed " << seed;
        firstSum += first;
        bestSum += run.bestCost;
        firstCusps += cuspCount(run.firstSegments);
        bestCusps += cuspCount(run.segments);
    }
    ASSERT_GE(solved, 4);
    std::printf("dead end, anytime: mean cost %.1f -> %.1f m, mean cusps %.1f -> %.1f over %d seeds\n",
                firstSum / solved, bestSum / solved, static_cast<double>(firstCusps) / solved,
                static_cast<double>(bestCusps) / solved, solved);
}
