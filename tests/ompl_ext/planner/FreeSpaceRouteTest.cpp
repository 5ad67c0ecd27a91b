// The free-space route of the footprint centre against closed forms, and the route-guided search: a
// guided CurveBiRRT takes the short way round a disk field where the unguided one goes the long way; the
// curvature sign changes the searches' routes are compared by.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>

#include "../../support/PathChecks.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/FreeSpaceRoute.h"
#include "lastmile/ompl_ext/planner/RouteGuideSampler.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

using namespace lastmile;

namespace
{
    const CircleFootprint FOOTPRINT(4.0, 1.8);
    /** The tight guide's spread along and across the route, m. */
    constexpr double TIGHT_SIGMA_ALONG = 2.0;
    constexpr double TIGHT_SIGMA_ACROSS = 1.0;
    const Bounds OPEN_BOUNDS{-20.0, -20.0, 20.0, 20.0};

    /** The shortest path from (-a, 0) to (a, 0) round a disc of radius rho at the origin (rho < a):
        two tangents and the arc between their tangent points. */
    double closedFormAroundDisc(double a, double rho)
    {
        return 2.0 * std::sqrt(a * a - rho * rho) + rho * (M_PI - 2.0 * std::acos(rho / a));
    }

    /** The first path of a CurveBiRRT on \e sc, seeded \e seed, guided by \e guide with probability \e bias
        (none: setGuideSampler() not called), searched for at most 20000 iterations (empty when none). */
    std::vector<CurveSegment> firstPath(const Scenario &sc, unsigned int seed, const CurveBiRRT::GuideSampler *guide,
                                        double bias)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        const auto setup = makeScenarioSetup(sc);
        auto planner = std::dynamic_pointer_cast<CurveBiRRT>(setup->getPlanner());
        planner->setSeed(seed);
        if (guide)
            planner->setGuideSampler(*guide, bias);
        setup->setup();
        const ompl::base::PlannerTerminationCondition iterations([&planner]
                                                                 { return planner->iterationCount() >= 20000; });
        if (setup->solve(iterations) != ompl::base::PlannerStatus::EXACT_SOLUTION)
            return {};
        EXPECT_EQ(test::firstPathViolation(sc, planner->solutionSegments()), "") << sc.name << " seed " << seed;
        return planner->solutionSegments();
    }

    /** Samples around \e sc's free-space route (led along the start and goal headings for a turning radius),
        spread 2 m along and 1 m across it: a first path follows so tight a guide closely (the defaults' wider
        spread serves the improvement after it). */
    CurveBiRRT::GuideSampler routeGuide(const Scenario &sc, double &routeLength)
    {
        const CollisionWorld world(sc);
        const FreeSpaceRoute route(world, sc.start.pose, sc.goal.pose, 1.0 / sc.vehicle.maxCurvature);
        EXPECT_TRUE(route.found()) << sc.name;
        routeLength = route.length();
        const auto sampler =
            std::make_shared<const RouteGuideSampler>(route.points(), TIGHT_SIGMA_ALONG, TIGHT_SIGMA_ACROSS);
        return [sampler](ompl::RNG &rng) { return sampler->sample(rng); };
    }
} // namespace

// Oracle: the closed form of the shortest path round a disc, for the disc grown by the footprint's
// circle radius (the centre's free space). The route is within a cell of it, and goes round the disc,
// not through it (a straight route would be 20 m, several cells shorter).
TEST(FreeSpaceRoute, RoundOneDiscWithinAGridCellOfTheClosedForm)
{
    for (const double radius : {2.0, 4.0, 6.0})
    {
        const CollisionWorld world(OPEN_BOUNDS, {DiskObstacle{Eigen::Vector2d::Zero(), radius}}, FOOTPRINT);
        const FreeSpaceRoute route(world, Eigen::Vector2d(-10.0, 0.0), Eigen::Vector2d(10.0, 0.0));
        ASSERT_TRUE(route.found()) << radius;
        const double expected = closedFormAroundDisc(10.0, radius + FOOTPRINT.radius());
        std::printf("disc %.0f m: route %.3f m, closed form %.3f m, %zu points\n", radius, route.length(), expected,
                    route.points().size());
        EXPECT_NEAR(route.length(), expected, route.resolution()) << radius;
        for (const Eigen::Vector2d &p : route.points())
            EXPECT_GE(p.norm(), radius + FOOTPRINT.radius() - route.resolution()) << radius;
    }
}

// Oracle: the open world's straight line; a wall across the world leaves no route (control: the same
// wall with a gap wider than the circle has one, through the gap).
TEST(FreeSpaceRoute, StraightInTheOpenNoneThroughAClosedWall)
{
    const CollisionWorld open(OPEN_BOUNDS, {}, FOOTPRINT);
    const FreeSpaceRoute straight(open, Eigen::Vector2d(-10.0, 3.0), Eigen::Vector2d(10.0, -2.0));
    ASSERT_TRUE(straight.found());
    EXPECT_EQ(straight.points().size(), 2u);
    EXPECT_NEAR(straight.length(), std::hypot(20.0, 5.0), 1e-9);

    // A 1 m thick wall along x = 0 from y = -20 to gapLow and from gapHigh to 20.
    const auto wall = [](double gapLow, double gapHigh)
    {
        std::vector<StaticObstacle> obstacles;
        for (const auto &[low, high] : {std::pair{-20.0, gapLow}, std::pair{gapHigh, 20.0}})
            if (high > low)
            {
                PolygonObstacle piece;
                piece.vertices = {{-0.5, low}, {0.5, low}, {0.5, high}, {-0.5, high}};
                obstacles.emplace_back(piece);
            }
        return obstacles;
    };
    const CollisionWorld closed(OPEN_BOUNDS, wall(20.0, 20.0), FOOTPRINT);
    EXPECT_FALSE(FreeSpaceRoute(closed, Eigen::Vector2d(-10.0, 0.0), Eigen::Vector2d(10.0, 0.0)).found());
    const CollisionWorld gap(OPEN_BOUNDS, wall(8.0, 12.0), FOOTPRINT);
    const FreeSpaceRoute throughGap(gap, Eigen::Vector2d(-10.0, 0.0), Eigen::Vector2d(10.0, 0.0));
    ASSERT_TRUE(throughGap.found());
    // Through the gap's centre line at y = 10 at the latest: at least the two straight legs to it.
    EXPECT_GE(throughGap.length(), 2.0 * std::hypot(10.0, 8.0 + FOOTPRINT.radius()) - throughGap.resolution());
    EXPECT_LE(throughGap.length(), 2.0 * std::hypot(10.0, 10.0) + throughGap.resolution());
}

// Oracle: the sampler's points lie around the route: their mean distance across a straight route is
// sigmaAcross * sqrt(2 / pi) (a half-normal's mean), and their positions along it cover its length.
TEST(RouteGuideSampler, GaussianAcrossAStraightRoute)
{
    const RouteGuideSampler sampler({{0.0, 0.0}, {10.0, 0.0}, {30.0, 0.0}}, 2.0, 0.5);
    ompl::RNG rng(7);
    double across = 0.0, along = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k)
    {
        const Eigen::Vector2d p = sampler.sample(rng);
        across += std::abs(p.y());
        along += p.x();
    }
    EXPECT_NEAR(across / n, 0.5 * std::sqrt(2.0 / M_PI), 0.01);
    EXPECT_NEAR(along / n, 15.0, 0.2);
    EXPECT_THROW(RouteGuideSampler({{0.0, 0.0}}), std::invalid_argument);
    EXPECT_THROW(RouteGuideSampler({{0.0, 0.0}, {1.0, 0.0}}, 0.0), std::invalid_argument);
}

// Oracle: the route's length (about the shortest drivable path's: the centre of every valid pose is in the
// middle circle's free space; the leads add a little). On these disk worlds the unguided first paths of
// seeds 1-6 often go round the disk field (the control: at least 12 of 30 longer than 1.3 x the route);
// the guided ones take the short way (at most 6 of 30, and at most half the unguided count).
TEST(RouteGuidedSearch, FirstPathsTakeTheShortWayWhereUnguidedOnesGoRound)
{
    int longUnguided = 0, longGuided = 0;
    for (const std::uint32_t world : {8u, 9u, 17u, 19u, 20u})
    {
        const Scenario sc = makeDiskWorld(world);
        double routeLength = 0.0;
        const CurveBiRRT::GuideSampler guide = routeGuide(sc, routeLength);
        for (unsigned int seed = 1; seed <= 6; ++seed)
        {
            const double unguided = totalLength(firstPath(sc, seed, nullptr, 0.0));
            const double guided = totalLength(firstPath(sc, seed, &guide, 0.5));
            std::printf("disk world %u seed %u: route %.1f m, unguided %.1f m, guided %.1f m\n", world, seed,
                        routeLength, unguided, guided);
            longUnguided += !(unguided > 0.0) || unguided > 1.3 * routeLength;
            longGuided += !(guided > 0.0) || guided > 1.3 * routeLength;
        }
    }
    EXPECT_GE(longUnguided, 12) << "the control: unguided searches no longer go the long way";
    EXPECT_LE(longGuided, 6);
    EXPECT_LE(2 * longGuided, longUnguided);
}

// Oracle: the planner without a guide. An empty guide, or probability 0, leaves the first path bit for bit
// the paper's (the same random sequence); the control: a guide with probability 0.5 changes it.
TEST(RouteGuidedSearch, WithoutAGuideThePathIsThePapers)
{
    const Scenario sc = makeDiskWorld(1);
    double routeLength = 0.0;
    const CurveBiRRT::GuideSampler guide = routeGuide(sc, routeLength);
    const CurveBiRRT::GuideSampler none;
    const std::vector<CurveSegment> paper = firstPath(sc, 3, nullptr, 0.0);
    ASSERT_FALSE(paper.empty());
    const auto same = [&paper](const std::vector<CurveSegment> &other)
    {
        if (other.size() != paper.size())
            return false;
        for (std::size_t k = 0; k < paper.size(); ++k)
            if (other[k].start.pose.x != paper[k].start.pose.x || other[k].start.pose.y != paper[k].start.pose.y ||
                other[k].curve.length() != paper[k].curve.length())
                return false;
        return true;
    };
    EXPECT_TRUE(same(firstPath(sc, 3, &none, 0.5)));
    EXPECT_TRUE(same(firstPath(sc, 3, &guide, 0.0)));
    EXPECT_FALSE(same(firstPath(sc, 3, &guide, 0.5)));
}

// Oracle: where the defaults guide. A finite improvement guides (a route at least the start-goal distance
// long, and the path valid by the dense check); the paper's first solution and a car that may reverse are
// not guided (no route computed).
TEST(RouteGuidedSearch, DefaultsGuideOnlyAFiniteImprovementOfAForwardCar)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Scenario sc = makeDiskWorld(8);
    const double distance = std::hypot(sc.goal.pose.x - sc.start.pose.x, sc.goal.pose.y - sc.start.pose.y);
    const ScenarioPlan guided = planScenario(sc, 0.3, defaultQualityOptions(0.15));
    ASSERT_TRUE(guided.solved());
    EXPECT_GE(guided.routeLength, distance);
    EXPECT_EQ(test::firstPathViolation(sc, guided.segments), "");
    EXPECT_EQ(planScenario(sc, 0.3, ScenarioPlanningOptions::firstSolution()).routeLength, 0.0);
    EXPECT_EQ(defaultQualityOptions(0.0).routeBias, 0.0);
    EXPECT_EQ(defaultQualityOptions(std::numeric_limits<double>::infinity()).routeBias, 0.0);
    Scenario reversing = sc;
    reversing.vehicle.maxReverseSpeed = 1.0;
    EXPECT_EQ(planScenario(reversing, 0.3, defaultQualityOptions(0.15)).routeLength, 0.0);
}

namespace
{
    /** Consecutive arcs of constant curvature \e kappas (1/m), each \e length m, from the origin. */
    std::vector<CurveSegment> arcs(const std::vector<double> &kappas, double length)
    {
        std::vector<CurveSegment> segments;
        PathNode start;
        for (const double kappa : kappas)
        {
            start.kappa = kappa;
            segments.push_back({start, CubicCurvatureCurve(kappa, 0.0, 0.0, 0.0, length)});
            start = segments.back().end();
        }
        return segments;
    }
} // namespace

// Oracle: counted by hand from arcs of constant curvature. A left, right, left weave has two sign
// changes; a straight between two left turns none; a right curve below WIGGLE_CURVATURE between two left
// turns none (the variant that counted every sign would find two); and a curvature that changes sign inside
// one cubic segment (kappa = 0.1 - 0.02 s over 10 m) one.
TEST(CurvatureSignChanges, CountsTurnsOfOppositeSignBeyondTheThreshold)
{
    EXPECT_EQ(curvatureSignChanges({}), 0);
    EXPECT_EQ(curvatureSignChanges(arcs({0.1, -0.1, 0.1}, 5.0)), 2);
    EXPECT_EQ(curvatureSignChanges(arcs({0.1, 0.0, 0.1}, 5.0)), 0);
    EXPECT_EQ(curvatureSignChanges(arcs({0.1, -0.5 * WIGGLE_CURVATURE, 0.1}, 5.0)), 0);
    EXPECT_EQ(curvatureSignChanges(arcs({0.1, -2.0 * WIGGLE_CURVATURE, 0.1}, 5.0)), 2);
    PathNode start;
    start.kappa = 0.1;
    const std::vector<CurveSegment> turning{{start, CubicCurvatureCurve(0.1, -0.02, 0.0, 0.0, 10.0)}};
    EXPECT_EQ(curvatureSignChanges(turning), 1);
}
