#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "lastmile/timing/tracking/ConstantVelocityKalmanFilter.h"
#include "lastmile/timing/tracking/RandomDraws.h"

using namespace lastmile::timing;

namespace
{
    Eigen::Vector2d noise(std::mt19937_64 &rng, double sigma)
    {
        const double x = standardNormal(rng);
        return sigma * Eigen::Vector2d(x, standardNormal(rng));
    }

    /** A random symmetric positive-definite 4x4 covariance. */
    Eigen::Matrix4d randomCovariance(std::mt19937_64 &rng)
    {
        Eigen::Matrix4d A;
        for (int i = 0; i < 16; ++i)
            A(i / 4, i % 4) = standardNormal(rng);
        return 0.1 * A * A.transpose() + 1e-3 * Eigen::Matrix4d::Identity();
    }
} // namespace

// Known velocity (zero, exactly) and no process noise: the filter is the running mean, variance sigma^2 / n.
TEST(KalmanFilter, StaticTargetVarianceShrinksLikeSigmaSquaredOverN)
{
    const double sigma = 0.2;
    std::mt19937_64 rng(1);
    ConstantVelocityKalmanFilter kf(0.0, sigma);
    const Eigen::Vector2d truth(3.0, -1.0);
    Eigen::Vector2d sum = truth + noise(rng, sigma);
    kf.initialize(sum, 0.0);
    for (int n = 2; n <= 200; ++n)
    {
        kf.predict(0.1);
        const Eigen::Vector2d z = truth + noise(rng, sigma);
        sum += z;
        kf.update(z);
        EXPECT_NEAR(kf.positionCovariance()(0, 0), sigma * sigma / n, 1e-12) << n;
        EXPECT_NEAR(kf.positionCovariance()(1, 1), sigma * sigma / n, 1e-12) << n;
        EXPECT_NEAR(kf.positionCovariance()(0, 1), 0.0, 1e-15);
        EXPECT_LT((kf.position() - sum / n).norm(), 1e-9) << n;
    }
}

// Unknown velocity, no process noise, a (nearly) flat velocity prior: the filter is the least-squares
// line through the measurements, with the closed-form variances of the fitted line at the last sample.
TEST(KalmanFilter, ConstantVelocityTargetMatchesLeastSquaresLine)
{
    const double sigma = 0.1, T = 0.1;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        std::mt19937_64 rng(seed);
        const Eigen::Vector2d p0(uniform01(rng) * 10.0, uniform01(rng) * 10.0), v(2.0 * uniform01(rng) - 1.0, 1.5);
        ConstantVelocityKalmanFilter kf(0.0, sigma);
        const int N = 40;
        Eigen::MatrixXd A(N, 2);
        Eigen::MatrixXd Z(N, 2);
        for (int i = 0; i < N; ++i)
        {
            const Eigen::Vector2d z = p0 + (i * T) * v + noise(rng, sigma);
            // Fit position at the LAST sample time: columns (1, t_i - t_last).
            A(i, 0) = 1.0;
            A(i, 1) = (i - (N - 1)) * T;
            Z.row(i) = z.transpose();
            if (i == 0)
                kf.initialize(z, 1e4);
            else
            {
                kf.predict(T);
                kf.update(z);
            }
        }
        const Eigen::MatrixXd fit = (A.transpose() * A).ldlt().solve(A.transpose() * Z); // rows: position, velocity
        EXPECT_NEAR(kf.position().x(), fit(0, 0), 1e-5);
        EXPECT_NEAR(kf.position().y(), fit(0, 1), 1e-5);
        EXPECT_NEAR(kf.velocity().x(), fit(1, 0), 1e-5);
        EXPECT_NEAR(kf.velocity().y(), fit(1, 1), 1e-5);
        const double n = N;
        const double varPos = sigma * sigma * (4 * n - 2) / (n * (n + 1));
        const double varVel = 12.0 * sigma * sigma / (T * T * n * (n * n - 1));
        EXPECT_NEAR(kf.positionCovariance()(0, 0), varPos, varPos * 1e-6);
        EXPECT_NEAR(kf.velocityCovariance()(1, 1), varVel, varVel * 1e-6);
        // And the estimate is near the truth: within 4 standard deviations.
        EXPECT_LT((kf.position() - (p0 + (N - 1) * T * v)).cwiseAbs().maxCoeff(), 4.0 * std::sqrt(varPos));
        EXPECT_LT((kf.velocity() - v).cwiseAbs().maxCoeff(), 4.0 * std::sqrt(varVel));
    }
}

// With process noise the filter still converges on a constant-velocity target, and its error is
// consistent with (no larger than) its covariance: the mean normalised estimation error squared
// over many seeds is at most the state dimension (4) plus sampling slack.
TEST(KalmanFilter, ConstantVelocityTargetConvergesWithProcessNoise)
{
    const double sigma = 0.1, T = 0.1, q = 0.5;
    double neesSum = 0.0;
    const int runs = 200;
    for (int seed = 1; seed <= runs; ++seed)
    {
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed) + 1000);
        const Eigen::Vector2d p0(0.0, 0.0), v(2.5, -1.0);
        ConstantVelocityKalmanFilter kf(q, sigma);
        kf.initialize(p0 + noise(rng, sigma), 3.0);
        for (int i = 1; i < 60; ++i)
        {
            kf.predict(T);
            kf.update(p0 + (i * T) * v + noise(rng, sigma));
        }
        Eigen::Vector4d err;
        err << kf.position() - (p0 + 59 * T * v), kf.velocity() - v;
        neesSum += err.dot(kf.covariance().ldlt().solve(err));
        // Each block's error within its own covariance: chi-square(2) 99.99 % quantile.
        const Eigen::Vector2d ep = err.head<2>(), ev = err.tail<2>();
        EXPECT_LT(ep.dot(kf.positionCovariance().inverse() * ep), 18.42) << seed;
        EXPECT_LT(ev.dot(kf.velocityCovariance().inverse() * ev), 18.42) << seed;
    }
    EXPECT_LT(neesSum / runs, 4.0 * 1.25);
    EXPECT_GT(neesSum / runs, 1.0); // not absurdly pessimistic either
}

TEST(KalmanFilter, PredictionCovarianceGrowsAsClosedForm)
{
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 50; ++trial)
    {
        const Eigen::Matrix4d P = randomCovariance(rng);
        const double q = 2.0 * uniform01(rng);
        ConstantVelocityKalmanFilter kf(q, 0.1);
        kf.initialize(Eigen::Vector4d(1, 2, 3, 4), P);
        for (double tau : {0.0, 0.1, 0.5, 1.0, 2.0, 3.0})
        {
            const Eigen::Matrix2d Ppp = P.topLeftCorner<2, 2>(), Pvv = P.bottomRightCorner<2, 2>();
            const Eigen::Matrix2d Ppv = P.topRightCorner<2, 2>();
            const Eigen::Matrix2d expected = Ppp + tau * (Ppv + Ppv.transpose()) + tau * tau * Pvv +
                                             q * tau * tau * tau / 3.0 * Eigen::Matrix2d::Identity();
            EXPECT_LT((kf.predictedPositionCovariance(tau) - expected).norm(), 1e-12 * (1.0 + expected.norm()));
            // Many small steps are one big step (the model is a semigroup).
            ConstantVelocityKalmanFilter stepped = kf;
            for (int i = 0; i < 20; ++i)
                stepped.predict(tau / 20.0);
            EXPECT_LT((stepped.positionCovariance() - expected).norm(), 1e-10 * (1.0 + expected.norm()));
            const Eigen::Matrix2d velExpected = Pvv + q * tau * Eigen::Matrix2d::Identity();
            EXPECT_LT((stepped.velocityCovariance() - velExpected).norm(), 1e-10 * (1.0 + velExpected.norm()));
            EXPECT_LT((stepped.position() - Eigen::Vector2d(1 + 3 * tau, 2 + 4 * tau)).norm(), 1e-12);
        }
    }
}

TEST(KalmanFilter, MahalanobisDistanceMatchesDefinitionAndIsChiSquare)
{
    std::mt19937_64 rng(11);
    ConstantVelocityKalmanFilter probe(0.3, 0.2);
    probe.initialize(Eigen::Vector4d(0, 0, 1, 0), randomCovariance(rng));
    for (int i = 0; i < 20; ++i)
    {
        const Eigen::Vector2d z = noise(rng, 1.0);
        const Eigen::Vector2d nu = z - probe.position();
        const Eigen::Matrix2d S = probe.covariance().topLeftCorner<2, 2>() + 0.04 * Eigen::Matrix2d::Identity();
        EXPECT_LT((probe.innovationCovariance() - S).norm(), 1e-14);
        EXPECT_NEAR(probe.mahalanobisSquared(z), nu.dot(S.inverse() * nu), 1e-10);
        EXPECT_NEAR(probe.mahalanobisDistance(z), std::sqrt(nu.dot(S.inverse() * nu)), 1e-10);
    }
    // Normalised innovations of a correctly modelled filter: chi-square with 2 dof (mean 2, and
    // P(d^2 > 13.8155) = 0.001). Truth simulated from the filter's own model (white acceleration).
    const double q = 0.5, sigma = 0.1, T = 0.1;
    int samples = 0, beyond = 0, beyond90 = 0;
    double sum = 0.0;
    for (int run = 0; run < 100; ++run)
    {
        ConstantVelocityKalmanFilter kf(q, sigma);
        Eigen::Vector4d x(0, 0, 1, 0.5);
        kf.initialize(x, Eigen::Matrix4d::Zero());
        // Exact sampling of Q(T) via its Cholesky factor.
        const Eigen::Matrix4d L = ConstantVelocityKalmanFilter::processNoise(T, q).llt().matrixL();
        for (int i = 0; i < 100; ++i)
        {
            Eigen::Vector4d w;
            for (int k = 0; k < 4; ++k)
                w(k) = standardNormal(rng);
            x = ConstantVelocityKalmanFilter::transition(T) * x + L * w;
            kf.predict(T);
            const Eigen::Vector2d z = x.head<2>() + noise(rng, sigma);
            const double d2 = kf.mahalanobisSquared(z);
            kf.update(z);
            sum += d2;
            ++samples;
            beyond += d2 > 13.815510557964274;
            beyond90 += d2 > 4.605170185988091;
        }
    }
    EXPECT_NEAR(sum / samples, 2.0, 0.1);
    EXPECT_NEAR(static_cast<double>(beyond90) / samples, 0.10, 0.015);
    EXPECT_LE(beyond, 30); // expected 10 of 10000
}

TEST(KalmanFilter, BadInputIsRejected)
{
    EXPECT_THROW(ConstantVelocityKalmanFilter(-1.0, 0.1), std::invalid_argument);
    EXPECT_THROW(ConstantVelocityKalmanFilter(0.1, 0.0), std::invalid_argument);
    EXPECT_THROW(ConstantVelocityKalmanFilter(NAN, 0.1), std::invalid_argument);
    ConstantVelocityKalmanFilter kf(0.1, 0.1);
    EXPECT_THROW(kf.initialize(Eigen::Vector2d(NAN, 0.0), 1.0), std::invalid_argument);
    EXPECT_THROW(kf.initialize(Eigen::Vector2d(0.0, 0.0), -1.0), std::invalid_argument);
    kf.initialize(Eigen::Vector2d(0.0, 0.0), 1.0);
    EXPECT_THROW(kf.predict(-0.1), std::invalid_argument);
    EXPECT_THROW(kf.predict(INFINITY), std::invalid_argument);
    EXPECT_THROW(kf.update(Eigen::Vector2d(0.0, INFINITY)), std::invalid_argument);
    EXPECT_TRUE(kf.state().allFinite()); // a rejected call leaves the filter untouched
}
