#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "CurveTestUtil.h"
#include "lastmile/ompl_ext/curves/CurveSolver.h"

using lastmile::CubicCurvatureCurve;
using lastmile::CurveSolver;
using lastmile::CurveSolverOptions;
using lastmile::CurveSolverResult;
using lastmile::CurveSolverStatus;
using lastmile::Pose2;

namespace
{
    constexpr double PI = 3.14159265358979323846;

    void expectValidCurve(const CurveSolverResult &r)
    {
        const CubicCurvatureCurve &c = r.curve;
        EXPECT_TRUE(std::isfinite(c.kappa0()) && std::isfinite(c.a()) && std::isfinite(c.b()) && std::isfinite(c.c()) &&
                    std::isfinite(c.length()));
        EXPECT_GT(c.length(), 0.0);
        EXPECT_FALSE(std::isnan(r.positionError));
        EXPECT_FALSE(std::isnan(r.headingError));
    }

    /** The solution re-integrated independently ends at the target. */
    void expectReaches(const CurveSolverResult &r, double dx, double dy, double dtheta, double tol)
    {
        const Pose2 e = lastmile::test::simpsonEndPose(r.curve);
        EXPECT_LT(std::hypot(e.x - dx, e.y - dy), tol);
        EXPECT_NEAR(e.theta, dtheta, tol);
    }
} // namespace

TEST(CurveSolver, JacobianMatchesFiniteDifferences)
{
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> k(-0.4, 0.4), len(0.5, 6.0);
    for (int i = 0; i < 200; ++i)
    {
        const double p0 = k(rng), p1 = k(rng), p2 = k(rng), p3 = k(rng), sf = len(rng);
        double pose[3], J[9];
        CurveSolver::endPoseAndJacobian(p0, p1, p2, p3, sf, pose, J);
        const double q[3] = {p1, p2, sf};
        for (int col = 0; col < 3; ++col)
        {
            const double h = 1e-6;
            double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
            qp[col] += h;
            qm[col] -= h;
            double pp[3], pm[3], dummy[9];
            CurveSolver::endPoseAndJacobian(p0, qp[0], qp[1], p3, qp[2], pp, dummy);
            CurveSolver::endPoseAndJacobian(p0, qm[0], qm[1], p3, qm[2], pm, dummy);
            for (int row = 0; row < 3; ++row)
            {
                const double fd = (pp[row] - pm[row]) / (2 * h);
                EXPECT_NEAR(J[3 * row + col], fd, 1e-6 * (1.0 + std::abs(fd))) << "row " << row << " col " << col;
            }
        }
        // The end pose agrees with the curve class (fromKnots + Gauss-Legendre) and with Simpson.
        const Pose2 ref = lastmile::test::simpsonEndPose(CubicCurvatureCurve::fromKnots(p0, p1, p2, p3, sf));
        EXPECT_NEAR(pose[0], ref.x, 1e-8);
        EXPECT_NEAR(pose[1], ref.y, 1e-8);
        EXPECT_NEAR(pose[2], ref.theta, 1e-12);
    }
}

TEST(CurveSolver, DenseGridOfTargetsReintegratedFinely)
{
    const CurveSolver solver;
    int total = 0, converged = 0;
    for (double r : {0.5, 1.0, 1.7, 2.5, 3.0, 4.0, 6.0})
        for (int bi = -5; bi <= 5; ++bi)
            for (double offset : {-0.3, -0.1, 0.0, 0.1, 0.3})
                for (double k0 : {-0.25, 0.0, 0.25})
                    for (double kf : {-0.25, 0.0, 0.25})
                    {
                        const double beta = 0.1 * bi, dtheta = 2 * beta + offset;
                        const double dx = r * std::cos(beta), dy = r * std::sin(beta);
                        const CurveSolverResult res = solver.solve(k0, kf, dx, dy, dtheta);
                        ++total;
                        expectValidCurve(res);
                        if (!res.converged())
                            continue;
                        ++converged;
                        EXPECT_LE(res.positionError, solver.options().positionTolerance);
                        EXPECT_NEAR(res.curve.kappa0(), k0, 1e-12);
                        EXPECT_NEAR(res.curve.kappaAt(res.curve.length()), kf, 1e-9);
                        expectReaches(res, dx, dy, dtheta, 1e-7);
                    }
    // |beta| <= 0.5 rad and |dtheta - 2 beta| <= 0.3 rad, r from 0.5 to 6 m: every one solves.
    EXPECT_EQ(converged, total);
}

TEST(CurveSolver, MirroredTargetNegatesKnots)
{
    const CurveSolver solver;
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> r(1.0, 4.0), b(-0.4, 0.4), o(-0.2, 0.2), k(-0.2, 0.2);
    for (int i = 0; i < 100; ++i)
    {
        const double rr = r(rng), beta = b(rng), dth = 2 * beta + o(rng), k0 = k(rng), kf = k(rng);
        const auto a = solver.solve(k0, kf, rr * std::cos(beta), rr * std::sin(beta), dth);
        const auto m = solver.solve(-k0, -kf, rr * std::cos(beta), -rr * std::sin(beta), -dth);
        ASSERT_TRUE(a.converged() && m.converged());
        EXPECT_NEAR(m.curve.length(), a.curve.length(), 1e-7);
        const auto ka = a.curve.knots(), km = m.curve.knots();
        for (int j = 0; j < 4; ++j)
            EXPECT_NEAR(km[j], -ka[j], 1e-6);
    }
}

TEST(CurveSolver, ReversedProblemGivesReversedCurve)
{
    const CurveSolver solver;
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> r(1.0, 4.0), b(-0.4, 0.4), o(-0.2, 0.2), k(-0.2, 0.2);
    for (int i = 0; i < 100; ++i)
    {
        const double rr = r(rng), beta = b(rng), dth = 2 * beta + o(rng), k0 = k(rng), kf = k(rng);
        const auto fwd = solver.solve(k0, kf, rr * std::cos(beta), rr * std::sin(beta), dth);
        ASSERT_TRUE(fwd.converged());
        // From the end turned by pi back to the start turned by pi, with curvatures negated and swapped.
        const Pose2 end{rr * std::cos(beta), rr * std::sin(beta), dth + PI};
        const Pose2 target = lastmile::relativePose(end, Pose2{0, 0, PI});
        const auto rev = solver.solve(-kf, -k0, target.x, target.y, lastmile::normalizeAngle(target.theta));
        ASSERT_TRUE(rev.converged());
        EXPECT_NEAR(rev.curve.length(), fwd.curve.length(), 1e-7);
        const auto kfwd = fwd.curve.knots(), krev = rev.curve.knots();
        for (int j = 0; j < 4; ++j)
            EXPECT_NEAR(krev[j], -kfwd[3 - j], 1e-6); // reversal swaps knot order (and negates)
    }
}

TEST(CurveSolver, ScaledTargetScalesLengthAndKnots)
{
    const CurveSolver solver;
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> b(-0.4, 0.4), o(-0.2, 0.2);
    for (int i = 0; i < 50; ++i)
    {
        const double beta = b(rng), dth = 2 * beta + o(rng);
        const auto base = solver.solve(0, 0, std::cos(beta), std::sin(beta), dth);
        ASSERT_TRUE(base.converged());
        for (double l : {0.5, 2.0, 5.0})
        {
            const auto s = solver.solve(0, 0, l * std::cos(beta), l * std::sin(beta), dth);
            ASSERT_TRUE(s.converged());
            EXPECT_NEAR(s.curve.length(), l * base.curve.length(), 1e-7 * l);
            const auto kb = base.curve.knots(), ks = s.curve.knots();
            for (int j = 0; j < 4; ++j)
                EXPECT_NEAR(ks[j], kb[j] / l, 1e-6);
        }
    }
}

TEST(CurveSolver, InvalidInputFailsCleanly)
{
    const CurveSolver solver;
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const double cases[][5] = {{nan, 0, 1, 0, 0}, {0, nan, 1, 0, 0}, {0, 0, nan, 0, 0},
                               {0, 0, 1, nan, 0}, {0, 0, 1, 0, nan}, {0, 0, inf, 0, 0},
                               {0, 0, 0, 0, 0},   {0, 0, 1, 0, 4.0}, {0, 0, 1, 0, -3.5}};
    for (const auto &c : cases)
    {
        const auto r = solver.solve(c[0], c[1], c[2], c[3], c[4]);
        EXPECT_EQ(r.status, CurveSolverStatus::InvalidInput);
        EXPECT_FALSE(r.converged());
        EXPECT_FALSE(r.feasible());
        expectValidCurve(r);
    }
}

TEST(CurveSolver, HardTargetsNeverGiveNaNOrNonPositiveLength)
{
    const CurveSolver solver;
    std::mt19937 rng(37);
    std::uniform_real_distribution<double> pos(-6, 6), th(-PI, PI), k(-2, 2);
    int converged = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const double dx = pos(rng), dy = pos(rng), dtheta = th(rng), k0 = k(rng), kf = k(rng);
        const auto r = solver.solve(k0, kf, dx, dy, dtheta);
        expectValidCurve(r);
        EXPECT_NE(r.status, CurveSolverStatus::InvalidInput);
        if (r.converged())
        {
            ++converged;
            expectReaches(r, dx, dy, dtheta, 1e-6);
        }
        else
        {
            EXPECT_GT(r.positionError + r.headingError, 0.0);
        }
    }
    EXPECT_GT(converged, 0);
    // A target straight behind cannot be reached by a short forward curve without a loop.
    const auto behind = solver.solve(0, 0, -2.0, 0.0, 0.0);
    expectValidCurve(behind);
}

TEST(CurveSolver, LimitFlagsMatchDenseSampling)
{
    CurveSolverOptions o;
    o.maxCurvature = 0.25;
    o.maxCurvatureRate = 0.15;
    const CurveSolver solver(o);
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> r(1.0, 3.0), b(-0.3, 0.3), off(-0.2, 0.2), k(-0.25, 0.25);
    int within = 0, outside = 0;
    for (int i = 0; i < 500; ++i)
    {
        const double rr = r(rng), beta = b(rng);
        const auto res = solver.solve(k(rng), k(rng), rr * std::cos(beta), rr * std::sin(beta), 2 * beta + off(rng));
        ASSERT_TRUE(res.converged());
        double maxK = 0, maxRate = 0;
        for (int j = 0; j <= 4000; ++j)
        {
            const double s = res.curve.length() * j / 4000;
            maxK = std::max(maxK, std::abs(res.curve.kappaAt(s)));
            maxRate = std::max(maxRate, std::abs(res.curve.curvatureRateAt(s)));
        }
        // Sampling can only miss a violation by its resolution; flags must agree away from the boundary.
        if (maxK > 0.25 + 1e-6)
        {
            EXPECT_FALSE(res.withinCurvatureLimit);
        }
        if (maxK < 0.25 - 1e-6)
        {
            EXPECT_TRUE(res.withinCurvatureLimit);
        }
        if (maxRate > 0.15 + 1e-6)
        {
            EXPECT_FALSE(res.withinCurvatureRateLimit);
        }
        if (maxRate < 0.15 - 1e-6)
        {
            EXPECT_TRUE(res.withinCurvatureRateLimit);
        }
        (res.feasible() ? within : outside)++;
    }
    EXPECT_GT(within, 0);
    EXPECT_GT(outside, 0);
}
