#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "CurveTestUtil.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

using lastmile::CubicCurvatureCurve;
using lastmile::Pose2;

namespace
{
    constexpr double PI = 3.14159265358979323846;

    CubicCurvatureCurve randomCurve(std::mt19937 &rng, double maxKnot, double minLength, double maxLength)
    {
        std::uniform_real_distribution<double> k(-maxKnot, maxKnot), len(minLength, maxLength);
        return CubicCurvatureCurve::fromKnots(k(rng), k(rng), k(rng), k(rng), len(rng));
    }
} // namespace

TEST(CubicCurvatureCurve, StraightLine)
{
    const CubicCurvatureCurve c(0, 0, 0, 0, 7.3);
    const Pose2 e = c.endPose();
    EXPECT_NEAR(e.x, 7.3, 1e-12);
    EXPECT_NEAR(e.y, 0.0, 1e-12);
    EXPECT_EQ(e.theta, 0.0);
    EXPECT_NEAR(c.poseAt(2.0).x, 2.0, 1e-12);
    EXPECT_EQ(c.maxAbsCurvature(), 0.0);
    EXPECT_EQ(c.maxAbsCurvatureRate(), 0.0);
}

TEST(CubicCurvatureCurve, CircularArcMatchesClosedForm)
{
    for (double k : {-0.5, -0.2, 0.05, 0.25, 1.0})
    {
        const CubicCurvatureCurve c(k, 0, 0, 0, 10.0);
        for (double s : {0.0, 0.7, 3.3, 6.0, 10.0})
        {
            const Pose2 p = c.poseAt(s);
            EXPECT_NEAR(p.x, std::sin(k * s) / k, 1e-9) << "k " << k << " s " << s;
            EXPECT_NEAR(p.y, (1 - std::cos(k * s)) / k, 1e-9) << "k " << k << " s " << s;
            EXPECT_NEAR(p.theta, k * s, 1e-12);
        }
    }
}

TEST(CubicCurvatureCurve, ClothoidEndsAtFresnelValues)
{
    const CubicCurvatureCurve c(0, PI, 0, 0, 1.0);
    const Pose2 e = c.endPose();
    EXPECT_NEAR(e.x, 0.7798934004, 1e-9);
    EXPECT_NEAR(e.y, 0.4382591474, 1e-9);
    EXPECT_NEAR(e.theta, PI / 2, 1e-14);
}

TEST(CubicCurvatureCurve, TenMetreCurvesAccurateAgainstFineSimpson)
{
    std::mt19937 rng(11);
    for (int i = 0; i < 200; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.5, 10.0, 10.0);
        const Pose2 ref = lastmile::test::simpsonEndPose(c, 40000);
        const Pose2 e = c.endPose();
        ASSERT_LT(std::hypot(e.x - ref.x, e.y - ref.y), 1e-6) << "curve " << i;
        ASSERT_NEAR(e.theta, ref.theta, 1e-12);
    }
}

TEST(CubicCurvatureCurve, KnotsRoundTrip)
{
    std::mt19937 rng(3);
    for (int i = 0; i < 100; ++i)
    {
        std::uniform_real_distribution<double> k(-0.3, 0.3);
        const double p[4] = {k(rng), k(rng), k(rng), k(rng)};
        const CubicCurvatureCurve c = CubicCurvatureCurve::fromKnots(p[0], p[1], p[2], p[3], 2.5);
        const auto q = c.knots();
        for (int j = 0; j < 4; ++j)
            EXPECT_NEAR(q[j], p[j], 1e-13);
    }
}

TEST(CubicCurvatureCurve, MirrorNegatesKnotsAndFlipsY)
{
    std::mt19937 rng(5);
    for (int i = 0; i < 50; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.3, 0.5, 5.0);
        const auto p = c.knots();
        const CubicCurvatureCurve m =
            CubicCurvatureCurve::fromKnots(-p[0], -p[1], -p[2], -p[3], c.length()); // independent of mirrored()
        const Pose2 e = c.endPose(), em = m.endPose(), em2 = c.mirrored().endPose();
        EXPECT_NEAR(em.x, e.x, 1e-12);
        EXPECT_NEAR(em.y, -e.y, 1e-12);
        EXPECT_NEAR(em.theta, -e.theta, 1e-12);
        EXPECT_NEAR(em2.y, -e.y, 1e-12);
    }
}

TEST(CubicCurvatureCurve, ReversalDrivesTheSameGeometryBackwards)
{
    std::mt19937 rng(7);
    for (int i = 0; i < 50; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.3, 0.5, 4.0);
        const CubicCurvatureCurve r = c.reversed();
        const double L = c.length();
        ASSERT_EQ(r.length(), L);
        for (double u : {0.0, 0.2, 0.5, 0.9, 1.0})
            EXPECT_NEAR(r.kappaAt(u * L), -c.kappaAt(L - u * L), 1e-12);
        // Start frame of the reversed curve: the original end, turned by pi.
        const Pose2 end = c.endPose();
        const Pose2 flippedEnd{end.x, end.y, end.theta + PI};
        // Every point of the reversed curve lies on the original one, driven backwards.
        for (double u : {0.0, 0.3, 0.6, 1.0})
        {
            const Pose2 onRev = lastmile::compose(flippedEnd, r.poseAt(u * L));
            const Pose2 onFwd = c.poseAt(L - u * L);
            EXPECT_NEAR(onRev.x, onFwd.x, 1e-8);
            EXPECT_NEAR(onRev.y, onFwd.y, 1e-8);
            EXPECT_NEAR(lastmile::angleDifference(onRev.theta, onFwd.theta + PI), 0.0, 1e-10);
        }
        const CubicCurvatureCurve rr = r.reversed();
        EXPECT_NEAR(rr.kappa0(), c.kappa0(), 1e-12);
        EXPECT_NEAR(rr.c(), c.c(), 1e-12);
    }
}

TEST(CubicCurvatureCurve, ScalingLengthScalesPoseAndShrinksCurvature)
{
    std::mt19937 rng(9);
    for (int i = 0; i < 50; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.3, 0.5, 4.0);
        const auto p = c.knots();
        for (double l : {0.5, 2.0, 3.7})
        {
            const CubicCurvatureCurve s =
                CubicCurvatureCurve::fromKnots(p[0] / l, p[1] / l, p[2] / l, p[3] / l, c.length() * l);
            const Pose2 e = c.endPose(), es = s.endPose();
            EXPECT_NEAR(es.x, l * e.x, 1e-11);
            EXPECT_NEAR(es.y, l * e.y, 1e-11);
            EXPECT_NEAR(es.theta, e.theta, 1e-12);
        }
    }
}

TEST(CubicCurvatureCurve, CurvatureExtremaMatchDenseSampling)
{
    std::mt19937 rng(13);
    for (int i = 0; i < 300; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.5, 0.5, 6.0);
        double k = 0, rate = 0;
        const int n = 20000;
        for (int j = 0; j <= n; ++j)
        {
            const double s = c.length() * j / n;
            k = std::max(k, std::abs(c.kappaAt(s)));
            rate = std::max(rate, std::abs(c.curvatureRateAt(s)));
        }
        // Exact maxima: never below a sample, and dense sampling gets within its resolution.
        EXPECT_GE(c.maxAbsCurvature(), k - 1e-15);
        EXPECT_LE(c.maxAbsCurvature(), k + 1e-6);
        EXPECT_GE(c.maxAbsCurvatureRate(), rate - 1e-15);
        EXPECT_LE(c.maxAbsCurvatureRate(), rate + 1e-6);
    }
}

TEST(CubicCurvatureCurve, DenseSamplingIncludesEndsAndRespectsSpacing)
{
    std::mt19937 rng(17);
    for (int i = 0; i < 20; ++i)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.3, 0.5, 4.0);
        for (double spacing : {0.02, 0.1, 0.7, 100.0})
        {
            const auto pts = c.sample(spacing);
            ASSERT_GE(pts.size(), 2u);
            EXPECT_EQ(pts.front().s, 0.0);
            EXPECT_EQ(pts.back().s, c.length());
            for (std::size_t j = 1; j < pts.size(); ++j)
                EXPECT_LE(pts[j].s - pts[j - 1].s, spacing + 1e-12);
            for (std::size_t j = 0; j < pts.size(); j += 7)
            {
                const Pose2 p = c.poseAt(pts[j].s);
                EXPECT_NEAR(pts[j].pose.x, p.x, 1e-8);
                EXPECT_NEAR(pts[j].pose.y, p.y, 1e-8);
                EXPECT_EQ(pts[j].kappa, c.kappaAt(pts[j].s));
            }
            const Pose2 e = c.endPose();
            EXPECT_NEAR(pts.back().pose.x, e.x, 1e-8);
            EXPECT_NEAR(pts.back().pose.y, e.y, 1e-8);
        }
    }
}

TEST(CubicCurvatureCurve, SubCurvesChainBackToTheWholeCurve)
{
    std::mt19937 rng(11);
    for (int trial = 0; trial < 200; ++trial)
    {
        const CubicCurvatureCurve c = randomCurve(rng, 0.3, 1.0, 12.0);
        // Split at random cuts; composing the pieces' end poses must land on the whole curve's poses,
        // and each piece's curvature must be the whole curve's at the same arc length.
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<double> cuts = {0.0, u(rng) * c.length(), u(rng) * c.length(), c.length()};
        std::sort(cuts.begin(), cuts.end());
        Pose2 at{0.0, 0.0, 0.0};
        for (std::size_t i = 1; i < cuts.size(); ++i)
        {
            if (!(cuts[i] > cuts[i - 1]))
                continue;
            const CubicCurvatureCurve piece = c.subCurve(cuts[i - 1], cuts[i]);
            EXPECT_NEAR(piece.length(), cuts[i] - cuts[i - 1], 1e-12);
            for (double f : {0.0, 0.37, 1.0})
                EXPECT_NEAR(piece.kappaAt(f * piece.length()), c.kappaAt(cuts[i - 1] + f * piece.length()), 1e-9);
            at = lastmile::compose(at, piece.endPose());
            const Pose2 expect = c.poseAt(cuts[i]);
            EXPECT_NEAR(at.x, expect.x, 1e-8);
            EXPECT_NEAR(at.y, expect.y, 1e-8);
            EXPECT_NEAR(lastmile::angleDifference(at.theta, expect.theta), 0.0, 1e-9);
        }
    }
    const CubicCurvatureCurve c(0.1, 0.0, 0.0, 0.0, 2.0);
    EXPECT_THROW(c.subCurve(1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(c.subCurve(-0.1, 1.0), std::invalid_argument);
    EXPECT_THROW(c.subCurve(0.5, 2.5), std::invalid_argument);
}

TEST(CubicCurvatureCurve, RejectsInvalidInput)
{
    EXPECT_THROW(CubicCurvatureCurve(0, 0, 0, 0, 0.0), std::invalid_argument);
    EXPECT_THROW(CubicCurvatureCurve(0, 0, 0, 0, -1.0), std::invalid_argument);
    EXPECT_THROW(CubicCurvatureCurve(std::nan(""), 0, 0, 0, 1.0), std::invalid_argument);
    EXPECT_THROW(CubicCurvatureCurve(0, 0, INFINITY, 0, 1.0), std::invalid_argument);
    EXPECT_THROW(CubicCurvatureCurve::fromKnots(0, 0, 0, 0, std::nan("")), std::invalid_argument);
    const CubicCurvatureCurve c(0.1, 0, 0, 0, 2.0);
    EXPECT_THROW(c.sample(0.0), std::invalid_argument);
    EXPECT_THROW(c.sample(-1.0), std::invalid_argument);
    EXPECT_THROW(c.sample(std::nan("")), std::invalid_argument);
    // Out-of-range arc lengths clamp.
    EXPECT_EQ(c.kappaAt(-5.0), c.kappaAt(0.0));
    EXPECT_NEAR(c.poseAt(50.0).x, c.endPose().x, 1e-15);
}
