#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "lastmile/timing/tracking/ConstantVelocityKalmanFilter.h"
#include "lastmile/timing/tracking/PredictionUncertainty.h"
#include "lastmile/timing/tracking/RandomDraws.h"

using namespace lastmile::timing;

TEST(PredictionUncertainty, LargestEigenvalueMatchesEigenSolver)
{
    std::mt19937_64 rng(3);
    for (int i = 0; i < 200; ++i)
    {
        Eigen::Matrix2d m;
        m << standardNormal(rng), standardNormal(rng), 0.0, standardNormal(rng);
        m(1, 0) = m(0, 1);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
        EXPECT_NEAR(largestEigenvalue2(m), es.eigenvalues()(1), 1e-12);
    }
}

// The growth law bounds the Kalman-predicted position covariance at every prediction time in the
// horizon (dense sampling), for random covariances and process noises.
TEST(PredictionUncertainty, BoundsThePredictedCovarianceOverTheHorizon)
{
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 500; ++trial)
    {
        Eigen::Matrix4d A;
        for (int i = 0; i < 16; ++i)
            A(i / 4, i % 4) = standardNormal(rng);
        const Eigen::Matrix4d P = (0.05 + uniform01(rng)) * A * A.transpose();
        const double q = trial % 5 == 0 ? 0.0 : uniform01(rng);
        const double tRef = 0.5 + 3.0 * uniform01(rng), horizon = 1.0 + 4.0 * uniform01(rng);
        ConstantVelocityKalmanFilter kf(q, 0.1);
        kf.initialize(Eigen::Vector4d::Zero(), P);
        const PredictionUncertainty u = boundPredictionUncertainty(P, q, tRef, horizon);
        for (int k = 0; k <= 300; ++k)
        {
            const double tau = horizon * k / 300.0;
            const double bound = u.sigma0 * u.sigma0 + u.sigmaRate * u.sigmaRate * tau * tau;
            const double actual = largestEigenvalue2(kf.predictedPositionCovariance(tau));
            ASSERT_GE(bound, actual * (1.0 - 1e-12)) << "trial " << trial << " tau " << tau;
        }
    }
}

// Position and velocity errors along one direction, fully correlated: Cauchy-Schwarz is an
// equality, so without process noise the bound is exact at the reference time.
TEST(PredictionUncertainty, TightAtTheReferenceTimeForCorrelatedErrors)
{
    const Eigen::Vector2d u = Eigen::Vector2d(1.0, 2.0).normalized();
    const double a = 0.3, b = 0.2, tRef = 2.0;
    Eigen::Vector4d g;
    g << a * u, b * u;
    const Eigen::Matrix4d P = g * g.transpose();
    const PredictionUncertainty pu = boundPredictionUncertainty(P, 0.0, tRef, 3.0);
    const double bound = pu.sigma0 * pu.sigma0 + pu.sigmaRate * pu.sigmaRate * tRef * tRef;
    EXPECT_NEAR(bound, (a + b * tRef) * (a + b * tRef), 1e-12);
    // Uncorrelated blocks: a = 0 gives sigma0 = 0, sigmaRate = b (+ process noise).
    Eigen::Matrix4d Pv = Eigen::Matrix4d::Zero();
    Pv(2, 2) = Pv(3, 3) = b * b;
    const PredictionUncertainty pv = boundPredictionUncertainty(Pv, 0.3, tRef, 3.0);
    EXPECT_NEAR(pv.sigma0, 0.0, 1e-15);
    EXPECT_NEAR(pv.sigmaRate * pv.sigmaRate, b * b + 0.3 * 3.0 / 3.0, 1e-12);
}

TEST(PredictionUncertainty, BadInputIsRejected)
{
    const Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    EXPECT_THROW(boundPredictionUncertainty(P, -1.0, 2.0, 3.0), std::invalid_argument);
    EXPECT_THROW(boundPredictionUncertainty(P, 0.1, 0.0, 3.0), std::invalid_argument);
    EXPECT_THROW(boundPredictionUncertainty(P, 0.1, 2.0, NAN), std::invalid_argument);
    Eigen::Matrix4d bad = P;
    bad(1, 2) = NAN;
    EXPECT_THROW(boundPredictionUncertainty(bad, 0.1, 2.0, 3.0), std::invalid_argument);
}
