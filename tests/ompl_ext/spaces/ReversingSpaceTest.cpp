#include <cmath>
#include <memory>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include "../../support/TestWorlds.h"
#include "lastmile/ompl_ext/objectives/ReversingLengthObjective.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    Scenario openWorld()
    {
        Scenario sc;
        sc.bounds = {-20, -20, 20, 20};
        sc.vehicle.maxCurvatureRate = 0.5;
        return sc;
    }

    /** The scenario's space information as the planner gets it; reversing from max_reverse_speed. */
    ob::SpaceInformationPtr makeSi(Scenario sc, bool reversing)
    {
        sc.vehicle.maxReverseSpeed = reversing ? 1.0 : 0.0;
        const ob::SpaceInformationPtr si = makeScenarioSetup(sc)->getSpaceInformation();
        si->setup();
        return si;
    }

    /** Writes the state (x, y, theta, kappa) into \e s. */
    void set(ob::State *s, double x, double y, double th, double k)
    {
        CurvatureStateSpace::fromNode(PathNode{Pose2{x, y, th}, k, 0.0, false}, s);
    }
} // namespace

// Oracle: straight back by 3 m. Without reversing there is no such motion (control).
TEST(ReversingSpace, StraightBackIsAMotionOnlyWithReversing)
{
    for (bool reversing : {false, true})
    {
        auto si = makeSi(openWorld(), reversing);
        ob::ScopedState<> a(si), b(si), m(si);
        set(a.get(), 0, 0, 0, 0);
        set(b.get(), -3, 0, 0, 0);
        EXPECT_EQ(si->checkMotion(a.get(), b.get()), reversing);
        if (!reversing)
        {
            EXPECT_GT(si->distance(a.get(), b.get()), 3.5);
            continue;
        }
        EXPECT_NEAR(si->distance(a.get(), b.get()), 3.0, 1e-6);
        si->getStateSpace()->interpolate(a.get(), b.get(), 0.5, m.get());
        const PathNode mid = CurvatureStateSpace::toNode(m.get());
        EXPECT_NEAR(mid.pose.x, -1.5, 1e-6);
        EXPECT_NEAR(mid.pose.y, 0.0, 1e-6);
        EXPECT_NEAR(mid.pose.theta, 0.0, 1e-6);
    }
}

// Oracle: the circle driven backwards, (-sin(k s)/k, (1 - cos(k s))/k, -k s) at constant curvature k.
TEST(ReversingSpace, InterpolateFollowsTheBackwardsArc)
{
    auto si = makeSi(openWorld(), true);
    const double k = 0.2, s = 4.0;
    ob::ScopedState<> a(si), b(si), m(si);
    set(a.get(), 0, 0, 0, k);
    set(b.get(), -std::sin(k * s) / k, (1 - std::cos(k * s)) / k, -k * s, k);
    EXPECT_NEAR(si->distance(a.get(), b.get()), s, 1e-6);
    si->getStateSpace()->interpolate(a.get(), b.get(), 0.25, m.get());
    const PathNode q = CurvatureStateSpace::toNode(m.get());
    EXPECT_NEAR(q.pose.x, -std::sin(k * s / 4) / k, 1e-6);
    EXPECT_NEAR(q.pose.y, (1 - std::cos(k * s / 4)) / k, 1e-6);
    EXPECT_NEAR(q.pose.theta, -k * s / 4, 1e-6);
    EXPECT_NEAR(q.kappa, k, 1e-6);
}

// The collision check looks behind the car on a reversed motion, not ahead: a disk behind blocks it, one
// ahead (where a forward reading of the same curve would drive) does not.
TEST(ReversingSpace, ReversedMotionIsCheckedWhereTheCarDrives)
{
    Scenario behind = openWorld(), ahead = openWorld();
    test::addDisk(behind, -4.2, 0.0, 0.5);
    test::addDisk(ahead, 4.2, 0.0, 0.5);
    for (const auto &[sc, free] : {std::make_pair(behind, false), std::make_pair(ahead, true)})
    {
        auto si = makeSi(sc, true);
        ob::ScopedState<> a(si), b(si);
        set(a.get(), 0, 0, 0, 0);
        set(b.get(), -2.0, 0, 0, 0);
        EXPECT_EQ(si->checkMotion(a.get(), b.get()), free);
    }
}

// Oracle: hand-summed costs: 3 m forward, 2 m back, 1 m forward = 3 + 2 x 2 + 1 + 2 cusps x 5.
TEST(ReversingLengthObjective, RouteCostWeighsReversingAndCusps)
{
    auto si = makeSi(openWorld(), true);
    const ReversingLengthObjective objective(si);
    std::vector<CurveSegment> segs;
    PathNode from;
    for (const auto &[length, reverse] : {std::make_pair(3.0, false), {2.0, true}, {1.0, false}})
    {
        from.reverse = reverse;
        segs.push_back(CurveSegment{from, CubicCurvatureCurve(0, 0, 0, 0, length)});
        from = segs.back().end();
    }
    EXPECT_NEAR(ReversingLengthObjective::routeCost(segs, objective.costs()), 18.0, 1e-12);
    EXPECT_NEAR(ReversingLengthObjective::routeCost({segs.front()}, objective.costs()), 3.0, 1e-12);
    ob::ScopedState<> a(si), b(si);
    set(a.get(), 0, 0, 0, 0);
    set(b.get(), -3, 0, 0, 0);
    EXPECT_NEAR(objective.motionCost(a.get(), b.get()).value(), 6.0, 1e-6);
    EXPECT_NEAR(objective.motionCost(b.get(), a.get()).value(), 3.0, 1e-6);
    EXPECT_THROW(ReversingLengthObjective(si, ReversingCosts{0.5, 5.0}), std::invalid_argument);
    EXPECT_THROW(ReversingLengthObjective(si, ReversingCosts{2.0, -1.0}), std::invalid_argument);
}
