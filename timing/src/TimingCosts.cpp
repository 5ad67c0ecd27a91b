#include "lastmile/timing/TimingCosts.h"

#include <algorithm>
#include <cmath>

namespace lastmile::timing
{
    int segmentConstraints(const SegmentResidualSpec &spec, double t0, double v0, double t1, double v1, double g[10],
                           double (*dg)[4], double scale[10])
    {
        const double dt = t1 - t0, ds = spec.ds, vmax = spec.maxSpeed, amax = spec.maxAccel;
        const double c = 3.0 * ds / dt - v0 - v1;
        const double as = 2.0 * (c - v0) / dt, ae = 2.0 * (v1 - c) / dt;
        const int count = spec.last ? 8 : 10;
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
        if (!spec.last)
        {
            g[8] = spec.speedFloor - v1;
            g[9] = v1 - vmax;
            scale[8] = scale[9] = vmax;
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
        return count;
    }

    SegmentResidual::SegmentResidual(const SegmentResidualSpec &spec, const AugmentedLagrangianState *al,
                                     std::size_t index)
        : spec_(spec), al_(al), index_(index)
    {
        set_num_residuals(residualCount(spec.last));
        mutable_parameter_block_sizes()->assign({2, spec.last ? 1 : 2});
    }

    bool SegmentResidual::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
    {
        const double t0 = parameters[0][0], v0 = parameters[0][1];
        const double t1 = parameters[1][0], v1 = spec_.last ? 0.0 : parameters[1][1];
        const double dt = t1 - t0;
        if (!(dt > MIN_SEGMENT_DURATION))
            return false;
        const bool wantJacobian = jacobians && (jacobians[0] || jacobians[1]);
        double g[10], dg[10][4], scale[10];
        const int constraints = segmentConstraints(spec_, t0, v0, t1, v1, g, wantJacobian ? dg : nullptr, scale);

        // Objective: sqrt(w_a) (a_start, a_end); a = +-(g + amax) of rows 2 and 4.
        double grad[7][4];
        const double sa = std::sqrt(spec_.accelWeight);
        residuals[0] = sa * (g[2] + spec_.maxAccel);
        residuals[1] = sa * (g[4] + spec_.maxAccel);
        if (wantJacobian)
            for (int k = 0; k < 4; ++k)
            {
                grad[0][k] = sa * dg[2][k];
                grad[1][k] = sa * dg[4][k];
            }

        // One residual per pair of opposite bounds (constraints 2p and 2p + 1): sqrt(rho) times the
        // norm of their positive shifted parts, so its square is exactly the two penalty terms.
        const double rho = al_->rho, sr = std::sqrt(rho);
        const double *lambda = al_->lambda.data() + index_;
        for (int pair = 0; 2 * pair < constraints; ++pair)
        {
            const int lo = 2 * pair, hi = lo + 1, row = 2 + pair;
            const double p = std::max(0.0, g[lo] / scale[lo] + lambda[lo] / rho);
            const double q = std::max(0.0, g[hi] / scale[hi] + lambda[hi] / rho);
            // Opposite bounds are rarely both active; then the norm keeps the value exact.
            const double norm = p > 0.0 && q > 0.0 ? std::hypot(p, q) : p + q;
            residuals[row] = sr * norm;
            if (!wantJacobian)
                continue;
            if (norm == 0.0)
                std::fill(grad[row], grad[row] + 4, 0.0);
            else
            {
                const double wp = sr * p / (norm * scale[lo]), wq = sr * q / (norm * scale[hi]);
                for (int j = 0; j < 4; ++j)
                    grad[row][j] = wp * dg[lo][j] + wq * dg[hi][j];
            }
        }
        if (spec_.last)
        {
            const double st = std::sqrt(2.0 * spec_.timeWeight);
            residuals[6] = st * (t1 - spec_.startTime);
            if (wantJacobian)
            {
                grad[6][0] = grad[6][1] = grad[6][3] = 0.0;
                grad[6][2] = st;
            }
        }

        if (!wantJacobian)
            return true;
        // Row-major blocks: (t_i, v_i) and (t_{i+1}, v_{i+1}) or (t_{i+1}).
        const int rows = num_residuals();
        if (jacobians[0])
            for (int r = 0; r < rows; ++r)
            {
                jacobians[0][2 * r] = grad[r][0];
                jacobians[0][2 * r + 1] = grad[r][1];
            }
        if (jacobians[1])
        {
            const int width = spec_.last ? 1 : 2;
            for (int r = 0; r < rows; ++r)
                for (int j = 0; j < width; ++j)
                    jacobians[1][width * r + j] = grad[r][2 + j];
        }
        return true;
    }
} // namespace lastmile::timing
