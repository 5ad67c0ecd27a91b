#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "../../support/TestWorlds.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/EllipseSampler.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveEndPoseCache.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/CurvePoseChain.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"
#include "lastmile/ompl_ext/spaces/CurveStatePropagator.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

using namespace lastmile;
using lastmile::test::addDisk;
namespace ob = ompl::base;

namespace
{
    Scenario emptyWorld()
    {
        Scenario sc = makeDiskWorld(1);
        sc.staticObstacles.clear();
        return sc;
    }

    ob::SpaceInformationPtr makeSi(const Scenario &sc, std::shared_ptr<const CollisionWorld> *worldOut = nullptr)
    {
        auto space = std::make_shared<CurvatureStateSpace>(sc.vehicle);
        space->setBounds(sc.bounds);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        auto world = std::make_shared<const CollisionWorld>(sc);
        si->setStateValidityChecker(std::make_shared<FootprintValidityChecker>(si, world));
        si->setMotionValidator(std::make_shared<CurveMotionValidator>(si, world));
        si->setup();
        if (worldOut)
            *worldOut = world;
        return si;
    }

    void set(ob::State *s, double x, double y, double th, double k)
    {
        PathNode n;
        n.pose = {x, y, th};
        n.kappa = k;
        CurvatureStateSpace::fromNode(n, s);
    }
} // namespace

// Oracle: a constant-curvature arc, (sin(k s)/k, (1 - cos(k s))/k, k s).
TEST(CurvatureStateSpace, DistanceAndInterpolateFollowTheArc)
{
    const Scenario sc = emptyWorld();
    auto si = makeSi(sc);
    const double k = 0.1, s = 3.0;
    ob::ScopedState<> a(si), b(si), m(si);
    set(a.get(), 0, 0, 0, k);
    set(b.get(), std::sin(k * s) / k, (1 - std::cos(k * s)) / k, k * s, k);
    EXPECT_NEAR(si->distance(a.get(), b.get()), s, 1e-6);
    si->getStateSpace()->interpolate(a.get(), b.get(), 0.5, m.get());
    const PathNode mid = CurvatureStateSpace::toNode(m.get());
    EXPECT_NEAR(mid.pose.x, std::sin(k * s / 2) / k, 1e-6);
    EXPECT_NEAR(mid.pose.y, (1 - std::cos(k * s / 2)) / k, 1e-6);
    EXPECT_NEAR(mid.kappa, k, 1e-6);
    EXPECT_NEAR(si->distance(a.get(), a.get()), 0.0, 1e-12);
    // Behind: no forward curve; the estimate is used and exceeds the straight-line distance.
    EXPECT_GT(si->distance(b.get(), a.get()), std::hypot(b[0], b[1]));
}

TEST(CurvatureStateSpace, OmplSanityChecksPass)
{
    auto si = makeSi(emptyWorld());
    EXPECT_NO_THROW(si->getStateSpace()->sanityChecks());
}

// Oracle: a state displaced by e (position, heading or curvature) is at most about e away, whichever
// way the displacement points; the "target behind" penalty alone is pi / kmax = 12.6 m here.
TEST(CurvatureStateSpace, DistanceGoesToZeroAsStatesConverge)
{
    auto si = makeSi(emptyWorld());
    ob::ScopedState<> a(si), b(si);
    // Two cases that once went wrong: 1e-12 m behind at heading 0 (12.566 m before), 1e-12 m in y at 0.7 (5.6 m).
    set(a.get(), 3, 4, 0, 0);
    set(b.get(), 3 - 1e-12, 4, 0, 0);
    EXPECT_LE(si->distance(a.get(), b.get()), 2e-12);
    set(a.get(), 3, 4, 0.7, 0);
    set(b.get(), 3, 4 + 1e-12, 0.7, 0);
    EXPECT_LE(si->distance(a.get(), b.get()), 2e-12);
    EXPECT_LE(si->distance(b.get(), a.get()), 2e-12); // -y is behind at yaw 0.7: 2 * 0.7 / kmax = 5.6 m before
    // Every direction in (x, y, theta, kappa) and every size from 1e-10 down to 1e-15.
    ompl::RNG rng(11);
    const double kmax = emptyWorld().vehicle.maxCurvature;
    for (int i = 0; i < 2000; ++i)
    {
        const double x = rng.uniformReal(0, 20), y = rng.uniformReal(0, 20), th = rng.uniformReal(-3, 3);
        const double k = rng.uniformReal(-0.9 * kmax, 0.9 * kmax);
        const double e = std::pow(10.0, rng.uniformReal(-15, -10));
        const double dx = rng.gaussian01(), dy = rng.gaussian01(), dth = rng.gaussian01(), dk = rng.gaussian01();
        const double norm = std::sqrt(dx * dx + dy * dy + dth * dth + dk * dk);
        set(a.get(), x, y, th, k);
        set(b.get(), x + e * dx / norm, y + e * dy / norm, th + e * dth / norm, k + e * dk / norm);
        // Plain estimate: d + 2 |dtheta| / 5 + |dkappa| / rate (rate 0.15) <= e (1 + 0.4 + 6.7).
        const double bound = 10.0 * e + 1e-15;
        ASSERT_LE(si->distance(a.get(), b.get()), bound) << "pair " << i << ", e = " << e;
        ASSERT_LE(si->distance(b.get(), a.get()), bound) << "pair " << i << ", e = " << e;
    }
    // Away from equality the penalty is kept: 1 cm straight behind is still a turn around.
    set(a.get(), 3, 4, 0, 0);
    set(b.get(), 3 - 0.01, 4, 0, 0);
    EXPECT_GT(si->distance(a.get(), b.get()), 10.0);
}

// Oracle: OMPL's convention (and its own spaces): interpolate() at t = 0 is the first state and at t = 1
// the second one, bit for bit; so the distance from the target to the t = 1 state is that of a state to
// itself, 0.
TEST(CurvatureStateSpace, InterpolateEndsAreExactlyTheEndStates)
{
    auto si = makeSi(emptyWorld());
    const ob::StateSpacePtr &space = si->getStateSpace();
    // Uniform states in the bounds (as OMPL's sampler, without touching OMPL's global seed).
    ompl::RNG rng(5);
    const double kmax = emptyWorld().vehicle.maxCurvature;
    const ob::RealVectorBounds &bounds = space->as<CurvatureStateSpace>()->getBounds();
    auto sample = [&](ob::State *s)
    {
        set(s, rng.uniformReal(bounds.low[0], bounds.high[0]), rng.uniformReal(bounds.low[1], bounds.high[1]),
            rng.uniformReal(-M_PI, M_PI), rng.uniformReal(-kmax, kmax));
    };
    ob::ScopedState<> a(si), b(si), c(si);
    for (int i = 0; i < 5000; ++i)
    {
        sample(a.get());
        sample(b.get());
        for (double t : {1.0, 1.5})
        {
            space->interpolate(a.get(), b.get(), t, c.get());
            ASSERT_TRUE(space->equalStates(c.get(), b.get())) << "pair " << i << ", t = " << t;
            ASSERT_EQ(si->distance(b.get(), c.get()), 0.0) << "pair " << i;
        }
        for (double t : {0.0, -0.5})
        {
            space->interpolate(a.get(), b.get(), t, c.get());
            ASSERT_TRUE(space->equalStates(c.get(), a.get())) << "pair " << i << ", t = " << t;
            ASSERT_EQ(si->distance(a.get(), c.get()), 0.0) << "pair " << i;
        }
    }
}

TEST(CurveMotionValidator, AcceptsFreeArcRejectsBlockedAndOverCurved)
{
    Scenario sc = emptyWorld();
    addDisk(sc, 10.0, 0.0, 1.0);
    auto si = makeSi(sc);
    ob::ScopedState<> a(si), b(si), c(si), d(si);
    set(a.get(), 0, 0, 0, 0);
    set(b.get(), 3, 0, 0, 0);
    set(c.get(), 8, 0, 0, 0); // straight into the disk's reach at x in [5.x, 8]
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));
    ob::ScopedState<> from(si);
    set(from.get(), 5, 0, 0, 0);
    EXPECT_FALSE(si->checkMotion(from.get(), c.get()));
    // A tight turn: needs |kappa| > kmax = 0.25.
    set(d.get(), 1.0, 1.0, M_PI / 2, 0);
    EXPECT_FALSE(si->checkMotion(a.get(), d.get()));
}

TEST(FootprintValidityChecker, CurvatureLimitAndClearance)
{
    std::shared_ptr<const CollisionWorld> world;
    Scenario sc = emptyWorld();
    addDisk(sc, 10.0, 0.0, 1.0);
    auto si = makeSi(sc, &world);
    ob::ScopedState<> a(si);
    set(a.get(), 0, 0, 0, 0.3);
    EXPECT_FALSE(si->isValid(a.get()));
    set(a.get(), 0, 0, 0, 0.25);
    EXPECT_TRUE(si->isValid(a.get()));
    EXPECT_NEAR(si->getStateValidityChecker()->clearance(a.get()), world->clearance(Pose2{0, 0, 0}), 1e-12);
}

// Oracle: OMPL's clearance is the distance to the nearest invalid state, so an invalid state has none
// (<= 0) even where its footprint is free (the world's clearance is 3 m there).
TEST(FootprintValidityChecker, InvalidStatesReportNoClearance)
{
    std::shared_ptr<const CollisionWorld> world;
    Scenario sc = emptyWorld();
    addDisk(sc, 10.0, 0.0, 1.0);
    auto si = makeSi(sc, &world);
    const ob::StateValidityCheckerPtr &checker = si->getStateValidityChecker();
    ob::ScopedState<> a(si);
    ASSERT_GE(world->clearance(Pose2{0, 0, 0}), 3.0); // to the bounds' edge
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (double k : {0.3, -0.3, nan, inf})
    {
        set(a.get(), 0, 0, 0, 0);
        a->as<CurvatureStateSpace::StateType>()->setKappa(k);
        double dist = 1.0;
        EXPECT_FALSE(checker->isValid(a.get(), dist)) << k;
        EXPECT_EQ(dist, 0.0) << k;
        EXPECT_EQ(checker->clearance(a.get()), 0.0) << k;
    }
    // Colliding footprint and over-curved: the world's (non-positive) clearance, not 0.
    set(a.get(), 8.0, 0.0, 0.0, 0.3);
    double dist = 1.0;
    EXPECT_FALSE(checker->isValid(a.get(), dist));
    EXPECT_EQ(dist, world->clearance(Pose2{8.0, 0.0, 0.0}));
    EXPECT_LE(dist, 0.0);
    // Non-finite position: -inf (there is no footprint to measure).
    for (double x : {nan, inf})
    {
        set(a.get(), 0, 0, 0, 0);
        a->as<CurvatureStateSpace::StateType>()->setX(x);
        EXPECT_FALSE(checker->isValid(a.get(), dist));
        EXPECT_EQ(dist, -inf);
    }
    // A valid state: the world's clearance.
    set(a.get(), 0, 0, 0, 0.25);
    EXPECT_TRUE(checker->isValid(a.get(), dist));
    EXPECT_EQ(dist, world->clearance(Pose2{0, 0, 0}));
}

TEST(CurveStatePropagator, ZeroControlDrivesTheArc)
{
    const Scenario sc = emptyWorld();
    auto space = std::make_shared<CurvatureStateSpace>(sc.vehicle);
    space->setBounds(sc.bounds);
    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space, 3);
    auto si = std::make_shared<ompl::control::SpaceInformation>(space, cspace);
    CurveStatePropagator prop(si);
    ob::ScopedState<> a(space), b(space);
    set(a.get(), 1, 2, 0.5, 0.2);
    ompl::control::Control *u = si->allocControl();
    auto *v = u->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    v[0] = v[1] = v[2] = 0.0;
    prop.propagate(a.get(), u, 2.0, b.get());
    const PathNode e = CurvatureStateSpace::toNode(b.get());
    const Pose2 local{std::sin(0.4) / 0.2, (1 - std::cos(0.4)) / 0.2, 0.4};
    const Pose2 want = compose(Pose2{1, 2, 0.5}, local);
    EXPECT_NEAR(e.pose.x, want.x, 1e-9);
    EXPECT_NEAR(e.pose.y, want.y, 1e-9);
    EXPECT_NEAR(e.pose.theta, want.theta, 1e-9);
    EXPECT_NEAR(e.kappa, 0.2, 1e-12);
    si->freeControl(u);
}

namespace
{
    /** \brief An empty disk world's control SpaceInformation with a FootprintValidityChecker and the propagator. */
    struct ControlSetup
    {
        std::shared_ptr<CurvatureStateSpace> space;
        ompl::control::SpaceInformationPtr si;
        std::shared_ptr<CurveStatePropagator> prop;
        ompl::control::Control *control{nullptr};

        ControlSetup()
        {
            const Scenario sc = emptyWorld();
            space = std::make_shared<CurvatureStateSpace>(sc.vehicle);
            space->setBounds(sc.bounds);
            auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space, 3);
            si = std::make_shared<ompl::control::SpaceInformation>(space, cspace);
            si->setStateValidityChecker(
                std::make_shared<FootprintValidityChecker>(si, std::make_shared<const CollisionWorld>(sc)));
            prop = std::make_shared<CurveStatePropagator>(si);
            control = si->allocControl();
        }
        ~ControlSetup() { si->freeControl(control); }
        ControlSetup(const ControlSetup &) = delete;
        ControlSetup &operator=(const ControlSetup &) = delete;

        void setControl(double a, double b, double c)
        {
            double *v = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
            v[0] = a;
            v[1] = b;
            v[2] = c;
        }
    };

    bool allNan(const ob::State *state)
    {
        const auto *s = state->as<CurvatureStateSpace::StateType>();
        return std::isnan(s->getX()) && std::isnan(s->getY()) && std::isnan(s->getYaw()) && std::isnan(s->getKappa());
    }
} // namespace

// Oracle: a control or duration that is not a number is not a motion; the validity checker must reject
// the result (a copy of the valid start would pass as a motion that went nowhere).
TEST(CurveStatePropagator, NonFiniteControlsAndDurationsGiveAnInvalidState)
{
    ControlSetup cs;
    ob::ScopedState<> start(cs.space), result(cs.space);
    set(start.get(), 10, 10, 0.3, 0.05);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const double bad[][4] = {{nan, 0, 0, 1.0},  {0, nan, 0, 1.0}, {0, 0, nan, 1.0}, {inf, 0, 0, 1.0},
                             {0, -inf, 0, 1.0}, {0, 0, 0, nan},   {0, 0, 0, inf},   {0, 0, 0, -1.0}};
    for (const auto &row : bad)
    {
        cs.setControl(row[0], row[1], row[2]);
        set(result.get(), 10, 10, 0.3, 0.05);
        cs.prop->propagate(start.get(), cs.control, row[3], result.get());
        EXPECT_FALSE(cs.si->isValid(result.get())) << row[0] << " " << row[1] << " " << row[2] << " d " << row[3];
        EXPECT_TRUE(allNan(result.get()));
    }
    // A non-finite start state is not driven either.
    ob::ScopedState<> broken(cs.space);
    set(broken.get(), 10, 10, 0.3, 0.0);
    broken->as<CurvatureStateSpace::StateType>()->setKappa(nan);
    cs.setControl(0, 0, 0);
    cs.prop->propagate(broken.get(), cs.control, 1.0, result.get());
    EXPECT_TRUE(allNan(result.get()));
    // Zero duration: 0 m driven, the start itself.
    cs.prop->propagate(start.get(), cs.control, 0.0, result.get());
    EXPECT_TRUE(cs.space->equalStates(result.get(), start.get()));
    EXPECT_TRUE(cs.si->isValid(result.get()));
}

// Oracle: hand-made polynomials whose limits are exceeded only inside the step, with valid ends.
// (1) kappa' = k (6 s^2 - 6 s + 1) on [0, 1] (the shifted Legendre polynomial): |kappa'| = k at both ends,
// integral 0, so kappa(1) = kappa(0); k = 0.3 > rate 0.15. (2) kappa = 0.2 + 0.1 s - 0.0125 s^2 on
// [0, 8]: kappa(8) = 0.2, |kappa'| <= 0.1, but kappa(4) = 0.4 > kmax = 0.25.
TEST(CurveStatePropagator, RejectsAStepBeyondTheLimitsInsideIt)
{
    ControlSetup cs;
    ASSERT_EQ(cs.space->vehicle().maxCurvatureRate, 0.15);
    ASSERT_EQ(cs.space->vehicle().maxCurvature, 0.25);
    ob::ScopedState<> start(cs.space), result(cs.space);
    set(start.get(), 10, 10, 0.0, 0.0);
    const double k = 0.3;
    cs.setControl(k, -3 * k, 2 * k);
    cs.prop->propagate(start.get(), cs.control, 1.0, result.get());
    EXPECT_TRUE(allNan(result.get()));
    EXPECT_FALSE(cs.si->isValid(result.get()));
    // The same shape at half the rate is drivable and ends at kappa(1) = 0, straight on almost.
    cs.setControl(k / 2, -3 * k / 2, k);
    cs.prop->propagate(start.get(), cs.control, 1.0, result.get());
    EXPECT_TRUE(cs.si->isValid(result.get()));
    EXPECT_NEAR(result->as<CurvatureStateSpace::StateType>()->getKappa(), 0.0, 1e-15);
    EXPECT_NEAR(result->as<CurvatureStateSpace::StateType>()->getX(), 11.0, 1e-3);

    set(start.get(), 6, 10, 0.0, 0.2);
    cs.setControl(0.1, -0.0125, 0.0);
    cs.prop->propagate(start.get(), cs.control, 8.0, result.get());
    EXPECT_TRUE(allNan(result.get()));
    EXPECT_FALSE(cs.si->isValid(result.get()));
    // A short step of the same control stays below kmax: kappa(0.4) = 0.2 + 0.04 - 0.002 = 0.238.
    cs.prop->propagate(start.get(), cs.control, 0.4, result.get());
    EXPECT_TRUE(cs.si->isValid(result.get()));
    EXPECT_NEAR(result->as<CurvatureStateSpace::StateType>()->getKappa(), 0.2 + 0.04 - 0.0125 * 0.16, 1e-12);
}

// Oracle: dkappa/ds = a + 2 b s + 3 c s^2 evaluated on a fine grid of each step.
TEST(CurveStatePropagator, RateLimitedControlBoundsKeepEveryStepWithinTheRate)
{
    ControlSetup cs;
    const double r = cs.space->vehicle().maxCurvatureRate, h = 0.5;
    const ob::RealVectorBounds bounds = CurveStatePropagator::rateLimitedControlBounds(cs.space->vehicle(), h);
    ASSERT_EQ(bounds.low.size(), 3u);
    auto maxRate = [h](double a, double b, double c)
    {
        double m = 0.0;
        for (int i = 0; i <= 1000; ++i)
        {
            const double s = h * i / 1000.0;
            m = std::max(m, std::abs(a + 2 * b * s + 3 * c * s * s));
        }
        return m;
    };
    // The corner with equal signs reaches the limit (the bounds are tight), no corner exceeds it.
    EXPECT_NEAR(maxRate(bounds.high[0], bounds.high[1], bounds.high[2]), r, 1e-12);
    ompl::RNG rng(3);
    ob::ScopedState<> start(cs.space), result(cs.space);
    for (int i = 0; i < 2000; ++i)
    {
        const double a = rng.uniformReal(bounds.low[0], bounds.high[0]);
        const double b = rng.uniformReal(bounds.low[1], bounds.high[1]);
        const double c = rng.uniformReal(bounds.low[2], bounds.high[2]);
        ASSERT_LE(maxRate(a, b, c), r * (1 + 1e-12));
        // From kappa = 0 a step changes kappa by at most r h (1/3 + 1/6 + 1/9) < kmax: always drivable.
        set(start.get(), 10, 10, rng.uniformReal(-3, 3), 0.0);
        cs.setControl(a, b, c);
        cs.prop->propagate(start.get(), cs.control, h, result.get());
        ASSERT_FALSE(allNan(result.get())) << a << " " << b << " " << c;
    }
    EXPECT_THROW(CurveStatePropagator::rateLimitedControlBounds(cs.space->vehicle(), 0.0), std::invalid_argument);
    EXPECT_THROW(CurveStatePropagator::rateLimitedControlBounds(VehicleParams{}, h), std::invalid_argument);
}

TEST(CurveStatePropagator, SstReachesAGoalAheadOnAnEmptyWorld)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(7);
    const Scenario sc = emptyWorld();
    auto space = std::make_shared<CurvatureStateSpace>(sc.vehicle);
    space->setBounds(sc.bounds);
    auto cspace = std::make_shared<ompl::control::RealVectorControlSpace>(space, 3);
    ob::RealVectorBounds cb(3);
    cb.setLow(0, -0.05);
    cb.setHigh(0, 0.05);
    cb.setLow(1, -0.01);
    cb.setHigh(1, 0.01);
    cb.setLow(2, -0.002);
    cb.setHigh(2, 0.002);
    cspace->setBounds(cb);
    ompl::control::SimpleSetup ss(cspace);
    auto si = ss.getSpaceInformation();
    auto world = std::make_shared<const CollisionWorld>(sc);
    ss.setStateValidityChecker(std::make_shared<FootprintValidityChecker>(si, world));
    ss.setStatePropagator(std::make_shared<CurveStatePropagator>(si));
    si->setPropagationStepSize(0.5);
    si->setMinMaxControlDuration(1, 6);
    ob::ScopedState<> start(space), goal(space);
    set(start.get(), 0, 0, 0, 0);
    set(goal.get(), 8, 1, 0, 0);
    ss.setStartAndGoalStates(start, goal, 2.0);
    ss.setPlanner(std::make_shared<ompl::control::SST>(si));
    const ob::PlannerStatus st = ss.solve(1.0);
    ASSERT_TRUE(st == ob::PlannerStatus::EXACT_SOLUTION || st == ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_LT(ss.getProblemDefinition()->getSolutionDifference(), 2.0);
}

TEST(EllipseSampler, SamplesLieInsideAndFillTheEllipseUniformly)
{
    const EllipseSampler e(Eigen::Vector2d(0, 0), Eigen::Vector2d(20, 20), 0.8, 1.0);
    ompl::RNG rng(3);
    int inner = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i)
    {
        const Eigen::Vector2d p = e.sample(rng);
        ASSERT_TRUE(e.contains(p));
        // Uniform: the concentric half-scale ellipse holds a quarter of the area.
        const Eigen::Vector2d q = e.centre() + 2.0 * (p - e.centre());
        if (e.contains(q))
            ++inner;
    }
    EXPECT_NEAR(static_cast<double>(inner) / n, 0.25, 0.02);
}

namespace
{
    /** A curve with random knots within +-kmax and a random length: the table's and the solver's kind. */
    CubicCurvatureCurve randomCurve(std::mt19937 &rng)
    {
        std::uniform_real_distribution<double> knot(-0.25, 0.25), length(0.05, 12.0);
        return CubicCurvatureCurve::fromKnots(knot(rng), knot(rng), knot(rng), knot(rng), length(rng));
    }

    double poseError(const Pose2 &a, const Pose2 &b)
    {
        return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(angleDifference(a.theta, b.theta))});
    }
} // namespace

// Oracles: advanceAlongCurve(), which integrates every pose from the curve's start (bit for bit while
// no pose between 0 and s has been asked for), and a fine step-by-step integration (5 cm steps from the
// start, each by the curve's 8-point rule: ~1e-14 m), against which both are judged. The chain is asked in
// a motion check's bisection order and in random order (beyond its capacity too), over 200 random curves
// of 5 cm to 12 m, half of them driven backwards.
TEST(CurvePoseChain, PosesEqualTheIntegratedOnesInAnyOrder)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0), coordinate(-50.0, 50.0), angle(-M_PI, M_PI);
    double worstChain = 0.0, worstDirect = 0.0;
    int exact = 0;
    for (int c = 0; c < 200; ++c)
    {
        const CubicCurvatureCurve curve = randomCurve(rng);
        PathNode start;
        start.pose = Pose2{coordinate(rng), coordinate(rng), angle(rng)};
        start.kappa = curve.kappa0();
        start.reverse = c % 4 >= 2;
        std::vector<double> order{0.0, curve.length()};
        if (c % 2 == 0)
            for (int depth = 1; depth <= 6; ++depth) // bisection: 1/2, then 1/4 and 3/4, ...
                for (int i = 1; i < (1 << depth); i += 2)
                    order.push_back(curve.length() * i / (1 << depth));
        else
            for (int i = 0; i < 90; ++i)
                order.push_back(curve.length() * unit(rng));
        CurvePoseChain chain(start.pose, curve, start.reverse);
        double smallestAsked = std::numeric_limits<double>::infinity();
        for (double s : order)
        {
            const Pose2 direct = advanceAlongCurve(start, curve, s).pose;
            const Pose2 local = s > 0.0 ? curve.subCurve(0.0, s).sample(0.05).back().pose : Pose2{};
            const Pose2 fine = compose(start.pose, start.reverse ? backwardsPose(local) : local);
            const Pose2 got = chain.at(s);
            EXPECT_EQ(got.theta, direct.theta);
            worstChain = std::max(worstChain, poseError(got, fine));
            worstDirect = std::max(worstDirect, poseError(direct, fine));
            if (s <= smallestAsked)
            {
                ASSERT_EQ(got.x, direct.x) << "curve " << c << " s " << s;
                ASSERT_EQ(got.y, direct.y) << "curve " << c << " s " << s;
                ++exact;
            }
            if (s > 0.0)
                smallestAsked = std::min(smallestAsked, s);
        }
        const Pose2 again = chain.at(order.back()), first = chain.at(order.back());
        EXPECT_EQ(again.x, first.x);
        EXPECT_EQ(again.y, first.y);
    }
    // Integrating from the start is good to CubicCurvatureCurve's stated ~1e-8 m; the chain, which starts
    // from such poses, is no worse.
    EXPECT_LT(worstDirect, 2e-8);
    EXPECT_LE(worstChain, worstDirect + 1e-12);
    EXPECT_GE(exact, 400); // the start and the end of every curve
}

// Oracle: endPose() itself, bit for bit, for three times as many curves as the cache has slots, asked
// for in one order and then again in another (hits, misses and evictions).
TEST(CurveEndPoseCache, ReturnsExactlyTheIntegratedEndPose)
{
    std::mt19937 rng(9);
    std::vector<CubicCurvatureCurve> curves;
    for (std::size_t i = 0; i < 3 * CURVE_END_POSE_CACHE_SLOTS; ++i)
        curves.push_back(randomCurve(rng));
    // Curves that differ only in the sign of a zero coefficient or in the last bit of the length.
    curves.emplace_back(0.0, 0.01, 0.0, 0.0, 3.0);
    curves.emplace_back(-0.0, 0.01, 0.0, 0.0, 3.0);
    curves.emplace_back(0.0, 0.01, 0.0, 0.0, std::nextafter(3.0, 4.0));
    for (int pass = 0; pass < 2; ++pass)
    {
        for (const CubicCurvatureCurve &curve : curves)
        {
            const Pose2 expected = curve.endPose();
            for (int repeat = 0; repeat < 2; ++repeat)
            {
                const Pose2 got = cachedEndPose(curve);
                ASSERT_EQ(got.x, expected.x);
                ASSERT_EQ(got.y, expected.y);
                ASSERT_EQ(got.theta, expected.theta);
            }
        }
        std::shuffle(curves.begin(), curves.end(), rng);
    }
    // curveEnd() (which uses it) is advanceAlongCurve() to the end, bit for bit.
    PathNode start;
    start.pose = Pose2{3.0, -2.0, 2.9};
    start.s = 7.0;
    for (std::size_t i = 0; i < 200; ++i)
    {
        const PathNode a = curveEnd(start, curves[i]), b = advanceAlongCurve(start, curves[i], curves[i].length());
        ASSERT_EQ(a.pose.x, b.pose.x);
        ASSERT_EQ(a.pose.y, b.pose.y);
        ASSERT_EQ(a.pose.theta, b.pose.theta);
        ASSERT_EQ(a.kappa, b.kappa);
        ASSERT_EQ(a.s, b.s);
    }
}
