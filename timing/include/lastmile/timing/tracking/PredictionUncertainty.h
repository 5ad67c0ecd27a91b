#pragma once

#include <Eigen/Core>

namespace lastmile::timing
{
    /** \brief The parameters of ConstantVelocityPrediction's growth law sigma(tau)^2 = sigma0^2 + (sigmaRate tau)^2. */
    struct PredictionUncertainty
    {
        double sigma0{0.0};    ///< m
        double sigmaRate{0.0}; ///< m/s
    };

    /** \brief Largest eigenvalue of a symmetric 2x2 matrix (closed form, never negative for a PSD input). */
    double largestEigenvalue2(const Eigen::Matrix2d &m);

    /**
     * \brief sigma0 and sigmaRate such that sigma0^2 + (sigmaRate tau)^2 bounds the largest eigenvalue
     * of the Kalman-predicted position covariance P_pos(tau) for every tau in [0, horizon].
     *
     * With the filter's covariance blocks P_pp, P_pv, P_vv and white-acceleration density q,
     * P_pos(tau) = P_pp + tau (P_pv + P_vp) + tau^2 P_vv + q tau^3 / 3 I. For a unit direction u,
     * Cauchy-Schwarz on the joint covariance gives u^T P_pos(tau) u <= (a + b tau)^2 + q tau^3 / 3
     * with a^2 = lambda_max(P_pp), b^2 = lambda_max(P_vv). Then
     * (a + b tau)^2 <= (1 + c) a^2 + (1 + 1/c) b^2 tau^2 for any c > 0, with equality at
     * tau = c a / b; c is chosen so that equality holds at \e referenceTime. Finally
     * q tau^3 / 3 <= (q horizon / 3) tau^2 on [0, horizon]. Hence
     *   sigma0^2    = (1 + c) a^2,
     *   sigmaRate^2 = (1 + 1/c) b^2 + q horizon / 3,   c = b referenceTime / a.
     * (a = 0 or b = 0 are the limits c -> infinity / c -> 0.) Beyond \e horizon the process-noise
     * part is under-estimated: the closed loop replans long before that.
     *
     * \throws std::invalid_argument for a non-finite covariance, q < 0, referenceTime <= 0 or horizon <= 0
     */
    PredictionUncertainty boundPredictionUncertainty(const Eigen::Matrix4d &covariance, double processNoiseDensity,
                                                     double referenceTime, double horizon);
} // namespace lastmile::timing
