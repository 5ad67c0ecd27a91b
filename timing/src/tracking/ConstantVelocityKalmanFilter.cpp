#include "lastmile/timing/tracking/ConstantVelocityKalmanFilter.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace lastmile::timing
{
    ConstantVelocityKalmanFilter::ConstantVelocityKalmanFilter(double processNoiseDensity, double measurementStd)
        : q_(processNoiseDensity), r_(measurementStd)
    {
        if (!(q_ >= 0.0) || !std::isfinite(q_))
            throw std::invalid_argument("Kalman filter: process noise density must be finite and >= 0");
        if (!(r_ > 0.0) || !std::isfinite(r_))
            throw std::invalid_argument("Kalman filter: measurement standard deviation must be finite and > 0");
    }

    void ConstantVelocityKalmanFilter::initialize(const Eigen::Vector2d &z, double velocityStd)
    {
        if (!z.allFinite())
            throw std::invalid_argument("Kalman filter: non-finite initial measurement");
        if (!(velocityStd >= 0.0) || !std::isfinite(velocityStd))
            throw std::invalid_argument("Kalman filter: initial velocity standard deviation must be finite and >= 0");
        x_ << z.x(), z.y(), 0.0, 0.0;
        P_.setZero();
        P_(0, 0) = P_(1, 1) = r_ * r_;
        P_(2, 2) = P_(3, 3) = velocityStd * velocityStd;
    }

    void ConstantVelocityKalmanFilter::initialize(const State &x, const Covariance &P)
    {
        if (!x.allFinite() || !P.allFinite())
            throw std::invalid_argument("Kalman filter: non-finite initial state or covariance");
        x_ = x;
        P_ = 0.5 * (P + P.transpose());
    }

    Eigen::Matrix4d ConstantVelocityKalmanFilter::transition(double dt)
    {
        Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
        F(0, 2) = F(1, 3) = dt;
        return F;
    }

    ConstantVelocityKalmanFilter::Covariance ConstantVelocityKalmanFilter::processNoise(double dt, double q)
    {
        Covariance Q = Covariance::Zero();
        const double pp = q * dt * dt * dt / 3.0, pv = q * dt * dt / 2.0, vv = q * dt;
        for (int a = 0; a < 2; ++a)
        {
            Q(a, a) = pp;
            Q(a, a + 2) = Q(a + 2, a) = pv;
            Q(a + 2, a + 2) = vv;
        }
        return Q;
    }

    void ConstantVelocityKalmanFilter::predict(double dt)
    {
        if (!(dt >= 0.0) || !std::isfinite(dt))
            throw std::invalid_argument("Kalman filter: prediction step dt must be finite and >= 0");
        const Eigen::Matrix4d F = transition(dt);
        x_ = F * x_;
        P_ = F * P_ * F.transpose() + processNoise(dt, q_);
        P_ = 0.5 * (P_ + P_.transpose());
    }

    Eigen::Vector2d ConstantVelocityKalmanFilter::innovation(const Eigen::Vector2d &z) const
    {
        return z - x_.head<2>();
    }

    Eigen::Matrix2d ConstantVelocityKalmanFilter::innovationCovariance() const
    {
        return P_.topLeftCorner<2, 2>() + r_ * r_ * Eigen::Matrix2d::Identity();
    }

    double ConstantVelocityKalmanFilter::mahalanobisSquared(const Eigen::Vector2d &z) const
    {
        const Eigen::Vector2d nu = innovation(z);
        // S >= R > 0, so the Cholesky factorisation always exists.
        return nu.dot(innovationCovariance().llt().solve(nu));
    }

    double ConstantVelocityKalmanFilter::mahalanobisDistance(const Eigen::Vector2d &z) const
    {
        return std::sqrt(mahalanobisSquared(z));
    }

    void ConstantVelocityKalmanFilter::update(const Eigen::Vector2d &z)
    {
        if (!z.allFinite())
            throw std::invalid_argument("Kalman filter: non-finite measurement");
        const Eigen::Matrix2d S = innovationCovariance();
        // K = P H^T S^-1; H selects the position, so P H^T is the first two columns of P.
        const Eigen::Matrix<double, 4, 2> PHt = P_.leftCols<2>();
        const Eigen::Matrix<double, 4, 2> K = S.llt().solve(PHt.transpose()).transpose();
        x_ += K * innovation(z);
        Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
        H(0, 0) = H(1, 1) = 1.0;
        const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;
        P_ = IKH * P_ * IKH.transpose() + (r_ * r_) * K * K.transpose();
        P_ = 0.5 * (P_ + P_.transpose());
    }

    Eigen::Matrix2d ConstantVelocityKalmanFilter::predictedPositionCovariance(double tau) const
    {
        const Eigen::Matrix4d F = transition(tau);
        const Covariance P = F * P_ * F.transpose() + processNoise(tau, q_);
        return 0.5 * (P.topLeftCorner<2, 2>() + P.topLeftCorner<2, 2>().transpose());
    }
} // namespace lastmile::timing
