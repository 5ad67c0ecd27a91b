#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/ompl_ext/spaces/CurveSegment.h"

using namespace lastmile;

namespace
{
    PathNode node(double x, double y, double theta, double kappa, bool reverse)
    {
        PathNode n;
        n.pose = {x, y, theta};
        n.kappa = kappa;
        n.reverse = reverse;
        return n;
    }

    /** A cubic-curvature curve with random knots in [-0.25, 0.25] and length in [1, 4] (seeded). */
    CubicCurvatureCurve randomCurve(ompl::RNG &rng)
    {
        return CubicCurvatureCurve::fromKnots(rng.uniformReal(-0.25, 0.25), rng.uniformReal(-0.25, 0.25),
                                              rng.uniformReal(-0.25, 0.25), rng.uniformReal(-0.25, 0.25),
                                              rng.uniformReal(1.0, 4.0));
    }

    void expectSamePose(const PathNode &a, const PathNode &b, double tol)
    {
        EXPECT_NEAR(a.pose.x, b.pose.x, tol);
        EXPECT_NEAR(a.pose.y, b.pose.y, tol);
        EXPECT_NEAR(angleDifference(a.pose.theta, b.pose.theta), 0.0, tol);
        EXPECT_NEAR(a.kappa, b.kappa, tol);
    }
} // namespace

// Oracle: backwards on a straight the car moves back by exactly the distance, heading fixed.
TEST(ReverseSegment, StraightMovesBackByTheLength)
{
    const PathNode start = node(1.0, 2.0, 0.3, 0.0, true);
    const CurveSegment seg{start, CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 2.5)};
    for (double s : {0.0, 0.7, 2.5})
    {
        const PathNode p = seg.at(s);
        EXPECT_NEAR(p.pose.x, 1.0 - s * std::cos(0.3), 1e-12);
        EXPECT_NEAR(p.pose.y, 2.0 - s * std::sin(0.3), 1e-12);
        EXPECT_NEAR(p.pose.theta, 0.3, 1e-12);
        EXPECT_NEAR(p.s, s, 1e-12);
        EXPECT_TRUE(p.reverse);
    }
    // Control: the same segment forward moves ahead.
    CurveSegment forward = seg;
    forward.start.reverse = false;
    EXPECT_NEAR(forward.end().pose.x, 1.0 + 2.5 * std::cos(0.3), 1e-12);
}

// Oracle: the closed-form circle driven backwards, theta = theta0 - k s,
// local position (-sin(k s)/k, (1 - cos(k s))/k).
TEST(ReverseSegment, ConstantCurvatureArcFollowsTheCircleBackwards)
{
    const double k = 0.2, theta0 = -1.1;
    const PathNode start = node(-3.0, 4.0, theta0, k, true);
    const CurveSegment seg{start, CubicCurvatureCurve(k, 0.0, 0.0, 0.0, 6.0)};
    for (int i = 0; i <= 12; ++i)
    {
        const double s = 0.5 * i;
        const double lx = -std::sin(k * s) / k, ly = (1.0 - std::cos(k * s)) / k;
        const PathNode p = seg.at(s);
        EXPECT_NEAR(p.pose.x, -3.0 + std::cos(theta0) * lx - std::sin(theta0) * ly, 1e-9);
        EXPECT_NEAR(p.pose.y, 4.0 + std::sin(theta0) * lx + std::cos(theta0) * ly, 1e-9);
        EXPECT_NEAR(angleDifference(p.pose.theta, theta0 - k * s), 0.0, 1e-12);
        EXPECT_NEAR(p.kappa, k, 1e-15);
    }
}

// Oracle: driving backwards from B to A traces the poses of driving forward from A to B with the same
// steering curvature, so the reverse segment B -> A at s is the forward A -> B at L - s. Heading and curvature
// are exact (1e-9); positions agree to the quadrature's accuracy on curves up to 4 m (a few 1e-9 m).
TEST(ReverseSegment, BackwardsFromBEqualsForwardToBSampledBackwards)
{
    ompl::RNG rng(7);
    for (int trial = 0; trial < 50; ++trial)
    {
        const CubicCurvatureCurve c = randomCurve(rng);
        const PathNode a =
            node(rng.uniformReal(-5, 5), rng.uniformReal(-5, 5), rng.uniformReal(-M_PI, M_PI), c.kappa0(), false);
        const CurveSegment forward{a, c};
        PathNode b = forward.end();
        b.reverse = true;
        b.s = 0.0;
        const CurveSegment backward{b, backwardsCurve(c)};
        EXPECT_NEAR(backward.curve.kappa0(), b.kappa, 1e-12);
        for (int i = 0; i <= 200; ++i)
        {
            const double s = c.length() * i / 200.0;
            const PathNode p = backward.at(s), q = forward.at(c.length() - s);
            expectSamePose(p, q, 1e-9 * c.length());
            EXPECT_NEAR(angleDifference(p.pose.theta, q.pose.theta), 0.0, 1e-12);
        }
    }
}

// Oracle: numerical derivatives of the reversed motion: dx/ds = -cos(theta), dy/ds = -sin(theta),
// dtheta/ds = -kappa.
TEST(ReverseSegment, KinematicsOfTheReversedMotion)
{
    ompl::RNG rng(11);
    const double h = 1e-4;
    for (int trial = 0; trial < 20; ++trial)
    {
        const CubicCurvatureCurve c = randomCurve(rng);
        const CurveSegment seg{node(0.5, -0.5, rng.uniformReal(-M_PI, M_PI), c.kappa0(), true), c};
        for (int i = 1; i < 20; ++i)
        {
            const double s = c.length() * i / 20.0;
            const PathNode lo = seg.at(s - h), mid = seg.at(s), hi = seg.at(s + h);
            EXPECT_NEAR((hi.pose.x - lo.pose.x) / (2 * h), -std::cos(mid.pose.theta), 1e-7);
            EXPECT_NEAR((hi.pose.y - lo.pose.y) / (2 * h), -std::sin(mid.pose.theta), 1e-7);
            EXPECT_NEAR(angleDifference(hi.pose.theta, lo.pose.theta) / (2 * h), -mid.kappa, 1e-7);
        }
    }
}

// A forward stretch, a cusp, a reversed stretch: samples continuous, s non-decreasing, the junction node
// carries the outgoing direction, the curvature is the same on both sides of the cusp.
TEST(ReverseSegment, SampledPathThroughACusp)
{
    const CubicCurvatureCurve first = CubicCurvatureCurve::fromKnots(0.0, 0.1, 0.15, 0.2, 3.0);
    const CurveSegment a{node(0, 0, 0, 0.0, false), first};
    PathNode cusp = a.end();
    cusp.reverse = true;
    const CurveSegment b{cusp, CubicCurvatureCurve::fromKnots(0.2, 0.1, -0.05, -0.2, 2.0)};
    const GeometricPath path = sampleSegments({a, b}, 0.05);
    ASSERT_GT(path.size(), 100u);
    std::size_t cuspIndex = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
    {
        EXPECT_GE(path[i].s, path[i - 1].s);
        EXPECT_LE(std::hypot(path[i].pose.x - path[i - 1].pose.x, path[i].pose.y - path[i - 1].pose.y), 0.05 + 1e-9);
        if (path[i].reverse != path[i - 1].reverse)
        {
            EXPECT_EQ(cuspIndex, 0u) << "one cusp only";
            cuspIndex = i;
        }
    }
    ASSERT_GT(cuspIndex, 0u);
    EXPECT_NEAR(path[cuspIndex].s, 3.0, 1e-12);
    EXPECT_NEAR(path[cuspIndex].kappa, 0.2, 1e-12);
    EXPECT_TRUE(path.back().reverse);
    EXPECT_NEAR(path.back().s, 5.0, 1e-12);
    // pathStateAt and segmentNodes see the same direction.
    std::vector<CurveSegment> segs{a, b};
    segs[1].start.s = 3.0;
    expectSamePose(pathStateAt(segs, 4.0), b.at(1.0), 1e-12);
    EXPECT_TRUE(segmentNodes(segs)[1].reverse);
}

// splitCurve() of a reversed curve: every piece reversed, the pieces trace the whole curve.
TEST(ReverseSegment, SplitReversedCurveTracesTheWhole)
{
    const CubicCurvatureCurve c = CubicCurvatureCurve::fromKnots(0.1, -0.2, 0.2, 0.05, 7.0);
    const PathNode start = node(2, 1, 0.4, 0.1, true);
    const std::vector<CurveSegment> pieces = splitCurve(start, c, 2.0);
    ASSERT_EQ(pieces.size(), 4u);
    const CurveSegment whole{start, c};
    for (const CurveSegment &p : pieces)
    {
        EXPECT_TRUE(p.start.reverse);
        for (double f : {0.0, 0.5, 1.0})
            expectSamePose(p.at(f * p.curve.length()), whole.at(p.start.s + f * p.curve.length()), 1e-9);
    }
}

// drivenOpposite() twice is the identity; once, it traces the same poses in the other order.
TEST(ReverseSegment, DrivenOppositeIsAnInvolution)
{
    ompl::RNG rng(3);
    std::vector<CurveSegment> segs;
    PathNode from = node(0, 0, 0.2, 0.0, false);
    for (int i = 0; i < 5; ++i)
    {
        const CubicCurvatureCurve c =
            CubicCurvatureCurve::fromKnots(from.kappa, rng.uniformReal(-0.2, 0.2), rng.uniformReal(-0.2, 0.2),
                                           rng.uniformReal(-0.2, 0.2), rng.uniformReal(1.0, 3.0));
        from.reverse = i >= 2;
        segs.push_back(CurveSegment{from, c});
        from = segs.back().end();
    }
    const std::vector<CurveSegment> opposite = drivenOpposite(segs);
    const double total = totalLength(segs);
    EXPECT_NEAR(totalLength(opposite), total, 1e-12);
    for (int i = 0; i <= 100; ++i)
        expectSamePose(pathStateAt(opposite, total * i / 100.0), pathStateAt(segs, total * (100 - i) / 100.0), 1e-9);
    EXPECT_FALSE(opposite.front().start.reverse);
    EXPECT_TRUE(opposite.back().start.reverse);
    const std::vector<CurveSegment> back = drivenOpposite(opposite);
    ASSERT_EQ(back.size(), segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i)
    {
        EXPECT_EQ(back[i].start.reverse, segs[i].start.reverse);
        expectSamePose(back[i].start, segs[i].start, 1e-9);
        EXPECT_NEAR(back[i].curve.kappaAt(1.0), segs[i].curve.kappaAt(1.0), 1e-12);
    }
}

// processPerStretch() hands every stretch to the process as a forward path and never a cusp; a forward path
// without cusps is handed over whole (control).
TEST(ReverseSegment, ProcessPerStretchNeverCrossesACusp)
{
    std::vector<CurveSegment> segs;
    PathNode from = node(0, 0, 0, 0.0, false);
    const bool directions[] = {false, false, true, true, true, false};
    for (bool reverse : directions)
    {
        from.reverse = reverse;
        segs.push_back(CurveSegment{from, CubicCurvatureCurve::fromKnots(from.kappa, 0.05, 0.1, 0.0, 2.0)});
        from = segs.back().end();
    }
    int calls = 0;
    const auto identity = [&](const std::vector<CurveSegment> &stretch)
    {
        ++calls;
        for (const CurveSegment &seg : stretch)
            EXPECT_FALSE(seg.start.reverse);
        return stretch;
    };
    const std::vector<CurveSegment> out = processPerStretch(segs, identity);
    EXPECT_EQ(calls, 3);
    ASSERT_EQ(out.size(), segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i)
    {
        EXPECT_EQ(out[i].start.reverse, segs[i].start.reverse);
        expectSamePose(out[i].start, segs[i].start, 1e-9);
        EXPECT_NEAR(out[i].start.s, segs[i].start.s, 1e-9);
    }
    calls = 0;
    const std::vector<CurveSegment> forwardOnly(segs.begin(), segs.begin() + 2);
    EXPECT_EQ(processPerStretch(forwardOnly, identity).size(), 2u);
    EXPECT_EQ(calls, 1);
}
