#include "lastmile/timing/TimingCosts.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lastmile::timing
{
    namespace
    {
        /** The positive shifted parts p, q of a pair of opposite bounds and their norm (see penaltyPair()). */
        struct PairTerms
        {
            double p, q, norm;
        };

        inline PairTerms pairTerms(double x, double floor, double top, double invScale, double lambdaLo,
                                   double lambdaHi, double invRho)
        {
            const double p = std::max(0.0, (floor - x) * invScale + lambdaLo * invRho);
            const double q = std::max(0.0, (x - top) * invScale + lambdaHi * invRho);
            return {p, q, p > 0.0 && q > 0.0 ? std::hypot(p, q) : p + q};
        }

        /** d(residual)/dx of a pair whose residual is sr * terms.norm. */
        inline double pairSlope(const PairTerms &terms, double sr, double invScale)
        {
            return terms.norm > 0.0 ? sr * (terms.q - terms.p) / terms.norm * invScale : 0.0;
        }

        /**
         * One residual for a pair of opposite bounds lo: (floor - x) / s <= 0 and hi: (x - top) / s <= 0
         * with multipliers \e lambdaLo, \e lambdaHi: sqrt(rho) times the norm of their positive shifted
         * parts, so its square is exactly the two penalty terms. Both are rarely active at once; then the
         * norm keeps the value exact. Writes the residual, returns d(residual)/dx.
         */
        inline double penaltyPair(double x, double floor, double top, double invScale, double lambdaLo, double lambdaHi,
                                  double sr, double invRho, double &residual)
        {
            const PairTerms terms = pairTerms(x, floor, top, invScale, lambdaLo, lambdaHi, invRho);
            residual = sr * terms.norm;
            return pairSlope(terms, sr, invScale);
        }
    } // namespace

    int segmentConstraints(const SegmentResidualSpec &spec, double t0, double v0, double t1, double v1, double g[10],
                           double (*dg)[4], double scale[10])
    {
        const double dt = t1 - t0 - spec.dwell, ds = spec.ds, vmax = spec.maxSpeed, amax = spec.maxAccel;
        const double c = 3.0 * ds / dt - v0 - v1;
        const double as = 2.0 * (c - v0) / dt, ae = 2.0 * (v1 - c) / dt;
        const bool endAtRest = spec.last || spec.endAtRest;
        const int count = endAtRest ? 8 : 10;
        g[0] = spec.speedFloor - c;
        g[1] = c - vmax;
        g[2] = as - amax;
        g[3] = -as - amax;
        g[4] = ae - amax;
        g[5] = -ae - amax;
        g[6] = spec.windowLower - t1;
        g[7] = t1 - spec.windowUpper;
        scale[0] = scale[1] = vmax;
        scale[2] = scale[3] = scale[4] = scale[5] = amax;
        scale[6] = scale[7] = 1.0;
        if (!endAtRest)
        {
            g[8] = spec.speedFloor - v1;
            g[9] = v1 - spec.endMaxSpeed;
            scale[8] = scale[9] = spec.endMaxSpeed;
        }
        if (!dg)
            return count;
        // Gradients of (c, as, ae) with respect to (t0, v0, t1, v1).
        const double dcDt = -3.0 * ds / (dt * dt);
        const double dasDt = 2.0 * dcDt / dt - as / dt, daeDt = -2.0 * dcDt / dt - ae / dt;
        const double gc[4] = {-dcDt, -1.0, dcDt, -1.0};
        const double gas[4] = {-dasDt, -4.0 / dt, dasDt, -2.0 / dt};
        const double gae[4] = {-daeDt, 2.0 / dt, daeDt, 4.0 / dt};
        for (int k = 0; k < 4; ++k)
        {
            dg[0][k] = -gc[k];
            dg[1][k] = gc[k];
            dg[2][k] = gas[k];
            dg[3][k] = -gas[k];
            dg[4][k] = gae[k];
            dg[5][k] = -gae[k];
            for (int r = 6; r < 10; ++r)
                dg[r][k] = 0.0;
        }
        dg[6][2] = -1.0;
        dg[7][2] = 1.0;
        dg[8][3] = -1.0;
        dg[9][3] = 1.0;
        // A speed held at rest is no variable.
        for (int r = 0; r < count; ++r)
        {
            if (spec.startAtRest)
                dg[r][1] = 0.0;
            if (endAtRest)
                dg[r][3] = 0.0;
        }
        return count;
    }

    SegmentResidual::SegmentResidual(const SegmentResidualSpec &spec, const AugmentedLagrangianState *al,
                                     std::size_t index)
        : spec_(spec), al_(al), index_(index), sqrtAccelWeight_(std::sqrt(spec.accelWeight)),
          sqrtTimeWeight_(std::sqrt(2.0 * spec.timeWeight)), invSpeed_(1.0 / spec.maxSpeed),
          invEndSpeed_(1.0 / spec.endMaxSpeed), invAccel_(1.0 / spec.maxAccel)
    {
        set_num_residuals(residualCount(spec.last));
        mutable_parameter_block_sizes()->assign({2, spec.last ? 1 : 2});
    }

    bool SegmentResidual::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
    {
        // The same constraints as segmentConstraints() (tested against it), written out for speed: Ceres
        // evaluates every segment about twice per iteration. The pairs use penaltyPair()'s own pieces, operation
        // for operation (bitwise the same values); the derivatives are only formed when asked for.
        const bool endAtRest = spec_.last || spec_.endAtRest;
        const double t0 = parameters[0][0], v0 = spec_.startAtRest ? 0.0 : parameters[0][1];
        const double t1 = parameters[1][0], v1 = endAtRest ? 0.0 : parameters[1][1];
        const double dt = t1 - t0 - spec_.dwell;
        if (!(dt > MIN_SEGMENT_DURATION))
            return false;
        const double inv = 1.0 / dt, ds = spec_.ds;
        const double c = 3.0 * ds * inv - v0 - v1;
        const double as = 2.0 * (c - v0) * inv, ae = 2.0 * (v1 - c) * inv;
        const double rho = al_->rho;
        // sqrt and division once per penalty value, not per call; compared bit for bit, so that every value
        // (+-0 and NaN included) gets exactly its own sqrt and reciprocal.
        if (std::memcmp(&rho, &rho_, sizeof rho) != 0)
        {
            rho_ = rho;
            sqrtRho_ = std::sqrt(rho);
            invRho_ = 1.0 / rho;
        }
        const double sr = sqrtRho_, invRho = invRho_;
        const double *lambda = al_->lambda.data() + index_;

        // Objective: sqrt(w_a) (a_start, a_end).
        const double sa = sqrtAccelWeight_;
        residuals[0] = sa * as;
        residuals[1] = sa * ae;

        // One residual per pair of opposite bounds (penaltyPair() without its slope, which is only formed
        // when Jacobians are asked for); kLo, kHi: their multipliers (segmentConstraints() order).
        auto pair = [&](int row, int kLo, int kHi, double x, double floor, double top, double invScale)
        {
            const PairTerms terms = pairTerms(x, floor, top, invScale, lambda[kLo], lambda[kHi], invRho);
            residuals[row] = sr * terms.norm;
            return terms;
        };
        const double floor = spec_.speedFloor, vmax = spec_.maxSpeed, amax = spec_.maxAccel;
        const PairTerms pc = pair(2, 0, 1, c, floor, vmax, invSpeed_);
        const PairTerms pas = pair(3, 3, 2, as, -amax, amax, invAccel_);
        const PairTerms pae = pair(4, 5, 4, ae, -amax, amax, invAccel_);
        const PairTerms pw = pair(5, 6, 7, t1, spec_.windowLower, spec_.windowUpper, 1.0);
        PairTerms pv{0.0, 0.0, 0.0};
        if (spec_.last)
            residuals[6] = sqrtTimeWeight_ * (t1 - spec_.startTime);
        else if (spec_.endAtRest)
            residuals[6] = 0.0; // v_{i+1} = 0 is fixed: the speed range holds
        else
            pv = pair(6, 8, 9, v1, floor, spec_.endMaxSpeed, invEndSpeed_);

        if (!jacobians || (!jacobians[0] && !jacobians[1]))
            return true;
        auto slope = [sr](const PairTerms &terms, double invScale) { return pairSlope(terms, sr, invScale); };
        const double fc = slope(pc, invSpeed_), fas = slope(pas, invAccel_), fae = slope(pae, invAccel_);
        const double fw = slope(pw, 1.0);
        // Gradients of (c, as, ae) with respect to (t0, v0, t1, v1).
        const double dcDt = -3.0 * ds * inv * inv;
        const double dasDt = (2.0 * dcDt - as) * inv, daeDt = (-2.0 * dcDt - ae) * inv;
        const double gc[4] = {-dcDt, -1.0, dcDt, -1.0};
        const double gas[4] = {-dasDt, -4.0 * inv, dasDt, -2.0 * inv};
        const double gae[4] = {-daeDt, 2.0 * inv, daeDt, 4.0 * inv};
        // Row-major blocks: (t_i, v_i) and (t_{i+1}, v_{i+1}) or (t_{i+1}); rows 5 and 6 depend on
        // t_{i+1} / v_{i+1} only.
        if (double *J = jacobians[0])
        {
            for (int j = 0; j < 2; ++j)
            {
                J[0 + j] = sa * gas[j];
                J[2 + j] = sa * gae[j];
                J[4 + j] = fc * gc[j];
                J[6 + j] = fas * gas[j];
                J[8 + j] = fae * gae[j];
                J[10 + j] = 0.0;
                J[12 + j] = 0.0;
            }
            if (spec_.startAtRest) // v_i is held at 0: its column is zero (so a solver never moves it)
                for (int row = 0; row < 7; ++row)
                    J[2 * row + 1] = 0.0;
        }
        if (double *J = jacobians[1])
        {
            if (spec_.last)
            {
                J[0] = sa * gas[2];
                J[1] = sa * gae[2];
                J[2] = fc * gc[2];
                J[3] = fas * gas[2];
                J[4] = fae * gae[2];
                J[5] = fw;
                J[6] = sqrtTimeWeight_;
            }
            else
            {
                for (int j = 0; j < 2; ++j)
                {
                    J[0 + j] = sa * gas[2 + j];
                    J[2 + j] = sa * gae[2 + j];
                    J[4 + j] = fc * gc[2 + j];
                    J[6 + j] = fas * gas[2 + j];
                    J[8 + j] = fae * gae[2 + j];
                }
                J[10] = fw;
                J[11] = 0.0;
                J[12] = 0.0;
                J[13] = slope(pv, invEndSpeed_);
                if (spec_.endAtRest) // v_{i+1} is held at 0
                    for (int row = 0; row < 7; ++row)
                        J[2 * row + 1] = 0.0;
            }
        }
        return true;
    }

    DepartureWindowResidual::DepartureWindowResidual(double windowLower, double windowUpper,
                                                     const AugmentedLagrangianState *al, std::size_t index)
        : windowLower_(windowLower), windowUpper_(windowUpper), al_(al), index_(index)
    {
    }

    bool DepartureWindowResidual::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
    {
        const double rho = al_->rho;
        const double *lambda = al_->lambda.data() + index_;
        const double d = penaltyPair(parameters[0][0], windowLower_, windowUpper_, 1.0, lambda[0], lambda[1],
                                     std::sqrt(rho), 1.0 / rho, residuals[0]);
        if (jacobians && jacobians[0])
        {
            jacobians[0][0] = d;
            jacobians[0][1] = 0.0; // v_0 is no variable
        }
        return true;
    }
} // namespace lastmile::timing
