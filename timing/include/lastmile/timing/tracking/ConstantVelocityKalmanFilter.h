#pragma once

#include <Eigen/Core>

namespace lastmile::timing
{
    /**
     * \brief A planar constant-velocity Kalman filter: state (x, y, vx, vy), position measurements.
     *
     * Process model: white acceleration noise of spectral density \e q (m^2/s^3) on each axis
     * independently (the "continuous white noise acceleration" model), so predicting by dt adds,
     * per axis, Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]. A target that changes its speed by dv within
     * a time T is followed without losing the gate when q is of the order of dv^2 / T.
     * Measurement model: z = (x, y) + white noise of standard deviation \e measurementStd per axis.
     */
    class ConstantVelocityKalmanFilter
    {
    public:
        using State = Eigen::Vector4d;
        using Covariance = Eigen::Matrix4d;

        /** \throws std::invalid_argument unless q >= 0 and measurementStd > 0, both finite */
        ConstantVelocityKalmanFilter(double processNoiseDensity, double measurementStd);

        /**
         * \brief Start from one measurement: position z with the measurement variance, velocity 0
         * with standard deviation \e velocityStd (the prior on the target's unknown speed).
         * \throws std::invalid_argument for a non-finite z or a negative/non-finite velocityStd
         */
        void initialize(const Eigen::Vector2d &z, double velocityStd);

        /** \brief Start from an explicit state and covariance. \throws std::invalid_argument for non-finite input */
        void initialize(const State &x, const Covariance &P);

        /** \brief Propagate by \e dt >= 0 seconds. \throws std::invalid_argument for a negative or non-finite dt */
        void predict(double dt);

        /** \brief Fuse a position measurement (Joseph form, so P stays symmetric positive semi-definite). */
        void update(const Eigen::Vector2d &z);

        /** \brief z - H x: the measurement residual before an update. */
        Eigen::Vector2d innovation(const Eigen::Vector2d &z) const;

        /** \brief S = H P H^T + R, the covariance of the innovation. */
        Eigen::Matrix2d innovationCovariance() const;

        /** \brief Squared Mahalanobis distance nu^T S^-1 nu: chi-square with 2 degrees of freedom for a true detection.
         */
        double mahalanobisSquared(const Eigen::Vector2d &z) const;

        /** \brief Mahalanobis distance of a detection: sqrt(mahalanobisSquared(z)). */
        double mahalanobisDistance(const Eigen::Vector2d &z) const;

        const State &state() const { return x_; }
        const Covariance &covariance() const { return P_; }
        Eigen::Vector2d position() const { return x_.head<2>(); }
        Eigen::Vector2d velocity() const { return x_.tail<2>(); }
        Eigen::Matrix2d positionCovariance() const { return P_.topLeftCorner<2, 2>(); }
        Eigen::Matrix2d velocityCovariance() const { return P_.bottomRightCorner<2, 2>(); }

        /** \brief The position covariance a prediction by \e tau would give, without changing the filter. */
        Eigen::Matrix2d predictedPositionCovariance(double tau) const;

        double processNoiseDensity() const { return q_; }
        double measurementStd() const { return r_; }

        /** \brief F(dt): x' = x + dt v. */
        static Eigen::Matrix4d transition(double dt);
        /** \brief Q(dt) of the white-acceleration model with density q. */
        static Covariance processNoise(double dt, double q);

    private:
        double q_;
        double r_;
        State x_{State::Zero()};
        Covariance P_{Covariance::Identity()};
    };
} // namespace lastmile::timing
