// bench_ompl's per-run path metrics against OMPL's own Dubins/Reeds-Shepp geometry and closed forms.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include "PathMetrics.h"
#include "QualityMetrics.h"
#include "lastmile/core/Scenario.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using lastmile::bench::PathSample;

namespace
{
    constexpr double RHO = 4.0;

    lastmile::CollisionWorld emptyWorld()
    {
        lastmile::Bounds b{-100.0, -100.0, 100.0, 100.0};
        return lastmile::CollisionWorld(b, {}, lastmile::CircleFootprint(4.0, 1.8));
    }

    template <class Space>
    std::shared_ptr<Space> makeSpace()
    {
        auto space = std::make_shared<Space>(RHO);
        ob::RealVectorBounds bounds(2);
        bounds.setLow(-100.0);
        bounds.setHigh(100.0);
        space->setBounds(bounds);
        return space;
    }

    og::PathGeometric twoStatePath(const ob::StateSpacePtr &space, double x0, double y0, double t0, double x1,
                                   double y1, double t1)
    {
        auto si = std::make_shared<ob::SpaceInformation>(space);
        ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
        a->setXY(x0, y0);
        a->setYaw(t0);
        b->setXY(x1, y1);
        b->setYaw(t1);
        return og::PathGeometric(si, a.get(), b.get());
    }

    /** Every sample lies on OMPL's own interpolation of the edge at the same fraction of its length. */
    template <class Space>
    void expectOnOmplCurve(const std::shared_ptr<Space> &space, const og::PathGeometric &path,
                           const std::vector<PathSample> &samples)
    {
        const double length = space->distance(path.getState(0), path.getState(1));
        ob::ScopedState<ob::SE2StateSpace> s(space);
        for (const PathSample &p : samples)
        {
            space->interpolate(path.getState(0), path.getState(1), length > 0 ? p.s / length : 0.0, s.get());
            ASSERT_NEAR(p.pose.x, s->getX(), 1e-6);
            ASSERT_NEAR(p.pose.y, s->getY(), 1e-6);
            ASSERT_NEAR(std::cos(p.pose.theta), std::cos(s->getYaw()), 1e-6);
            ASSERT_NEAR(std::sin(p.pose.theta), std::sin(s->getYaw()), 1e-6);
        }
    }
} // namespace

TEST(PathMetrics, DubinsSamplesLieOnOmplsCurveOverRandomPairs)
{
    auto space = makeSpace<ob::DubinsStateSpace>();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI);
    const auto world = emptyWorld();
    for (int i = 0; i < 50; ++i)
    {
        const auto path = twoStatePath(space, pos(rng), pos(rng), ang(rng), pos(rng), pos(rng), ang(rng));
        const auto samples = lastmile::bench::sampleDubinsPath(*space, RHO, path, 0.05);
        expectOnOmplCurve(space, path, samples);
        const auto m = lastmile::bench::measurePath(samples, world);
        EXPECT_NEAR(m.length, space->distance(path.getState(0), path.getState(1)), 1e-9);
        EXPECT_EQ(m.cusps, 0);
        EXPECT_LE(m.maxCurvature, 1.0 / RHO + 1e-12);
    }
}

TEST(PathMetrics, ReedsSheppSamplesLieOnOmplsCurveOverRandomPairs)
{
    auto space = makeSpace<ob::ReedsSheppStateSpace>();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI);
    const auto world = emptyWorld();
    for (int i = 0; i < 50; ++i)
    {
        const auto path = twoStatePath(space, pos(rng), pos(rng), ang(rng), pos(rng), pos(rng), ang(rng));
        const auto samples = lastmile::bench::sampleReedsSheppPath(*space, RHO, path, 0.05);
        expectOnOmplCurve(space, path, samples);
        EXPECT_NEAR(lastmile::bench::measurePath(samples, world).length,
                    space->distance(path.getState(0), path.getState(1)), 1e-9);
    }
}

TEST(PathMetrics, ClosedFormCases)
{
    const auto world = emptyWorld();
    auto dubins = makeSpace<ob::DubinsStateSpace>();
    // Straight ahead: no curvature, no jump.
    auto m = lastmile::bench::measurePath(
        lastmile::bench::sampleDubinsPath(*dubins, RHO, twoStatePath(dubins, 0, 0, 0, 10, 0, 0), 0.05), world);
    EXPECT_NEAR(m.length, 10.0, 1e-12);
    EXPECT_EQ(m.maxCurvature, 0.0);
    EXPECT_EQ(m.maxCurvatureJump, 0.0);
    // A quarter circle of radius RHO then straight: length pi/2 RHO + 5, full jump 1/RHO at the join.
    m = lastmile::bench::measurePath(
        lastmile::bench::sampleDubinsPath(*dubins, RHO, twoStatePath(dubins, 0, 0, 0, RHO, RHO + 5, M_PI / 2), 0.05),
        world);
    EXPECT_NEAR(m.length, M_PI / 2 * RHO + 5.0, 1e-9);
    EXPECT_NEAR(m.maxCurvature, 1.0 / RHO, 1e-12);
    EXPECT_NEAR(m.maxCurvatureJump, 1.0 / RHO, 1e-12);
    // Reeds-Shepp straight back: one reverse piece, no cusp; a sideways shift needs a cusp.
    auto rs = makeSpace<ob::ReedsSheppStateSpace>();
    auto back = lastmile::bench::sampleReedsSheppPath(*rs, RHO, twoStatePath(rs, 0, 0, 0, -5, 0, 0), 0.05);
    EXPECT_EQ(back.front().direction, -1);
    EXPECT_EQ(lastmile::bench::measurePath(back, world).cusps, 0);
    EXPECT_GE(lastmile::bench::measurePath(
                  lastmile::bench::sampleReedsSheppPath(*rs, RHO, twoStatePath(rs, 0, 0, 0, 0, 1.0, 0), 0.05), world)
                  .cusps,
              1);
    // Clearance: the footprint at the origin of the bounds' centre is far from everything but the bounds.
    EXPECT_GT(m.minClearance, 50.0);
    EXPECT_THROW(lastmile::bench::measurePath({}, world), std::invalid_argument);
    EXPECT_THROW(lastmile::bench::sampleDubinsPath(*dubins, RHO, twoStatePath(dubins, 0, 0, 0, 1, 0, 0), 0.0),
                 std::invalid_argument);
}

TEST(PathMetrics, LastmileCuspsAndCurvatureJumps)
{
    const auto world = emptyWorld();
    // 3 m forward along x, then 2 m straight back from its end: one cusp, no curvature change.
    lastmile::CurveSegment ahead{lastmile::PathNode{}, lastmile::CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 3.0)};
    lastmile::PathNode turnBack = ahead.end();
    turnBack.reverse = true;
    const lastmile::CurveSegment back{turnBack, lastmile::CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 2.0)};
    const auto samples = lastmile::bench::sampleCurvePath({ahead, back}, 0.05);
    EXPECT_EQ(samples.front().direction, 1);
    EXPECT_EQ(samples.back().direction, -1);
    EXPECT_NEAR(samples.back().pose.x, 1.0, 1e-9);
    auto m = lastmile::bench::measurePath(samples, world);
    EXPECT_EQ(m.cusps, 1);
    EXPECT_EQ(lastmile::bench::curvatureJumps(samples), 0);
    EXPECT_NEAR(m.length, 5.0, 1e-9);
    // Control: the second piece at constant curvature 0.25 makes one jump at the join.
    const lastmile::CurveSegment arc{turnBack, lastmile::CubicCurvatureCurve(0.25, 0.0, 0.0, 0.0, 2.0)};
    EXPECT_EQ(lastmile::bench::curvatureJumps(lastmile::bench::sampleCurvePath({ahead, arc}, 0.05)), 1);
    // A curvature ramp at lastmile's rate limit (0.15 1/m^2) is no jump.
    const lastmile::CurveSegment ramp{lastmile::PathNode{}, lastmile::CubicCurvatureCurve(0.0, 0.15, 0.0, 0.0, 1.5)};
    EXPECT_EQ(lastmile::bench::curvatureJumps(lastmile::bench::sampleCurvePath({ramp}, 0.05)), 0);
}
