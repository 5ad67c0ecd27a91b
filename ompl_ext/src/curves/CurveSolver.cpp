#include "lastmile/ompl_ext/curves/CurveSolver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "GaussLegendre.h"

namespace lastmile
{
    namespace
    {
        constexpr double PI = 3.14159265358979323846;
        /** Slack on the limit flags so that an end curvature exactly at the limit passes. */
        constexpr double LIMIT_SLACK = 1e-9;
        constexpr double INF = std::numeric_limits<double>::infinity();

        bool allFinite(const double *v, int n)
        {
            for (int i = 0; i < n; ++i)
                if (!std::isfinite(v[i]))
                    return false;
            return true;
        }

        /** Solves the 3x3 system J d = r with the adjugate; false when J is (nearly) singular. */
        bool solve3(const double J[9], const double r[3], double d[3])
        {
            const double A = J[4] * J[8] - J[5] * J[7], B = J[5] * J[6] - J[3] * J[8], C = J[3] * J[7] - J[4] * J[6];
            const double D = J[2] * J[7] - J[1] * J[8], E = J[0] * J[8] - J[2] * J[6], F = J[1] * J[6] - J[0] * J[7];
            const double G = J[1] * J[5] - J[2] * J[4], H = J[2] * J[3] - J[0] * J[5], I = J[0] * J[4] - J[1] * J[3];
            const double det = J[0] * A + J[1] * B + J[2] * C;
            double scale = 0.0;
            for (int i = 0; i < 9; ++i)
                scale = std::max(scale, std::abs(J[i]));
            if (!(std::abs(det) > 1e-14 * scale * scale * scale))
                return false;
            const double inv = 1.0 / det;
            d[0] = inv * (A * r[0] + D * r[1] + G * r[2]);
            d[1] = inv * (B * r[0] + E * r[1] + H * r[2]);
            d[2] = inv * (C * r[0] + F * r[1] + I * r[2]);
            return allFinite(d, 3);
        }

        struct Iterate
        {
            double q[3];    // p1, p2, sf
            double pose[3]; // end pose
            double J[9];
            double merit{INF};
            double posErr{INF};
            double headErr{INF};
        };
    } // namespace

    const char *toString(CurveSolverStatus status)
    {
        switch (status)
        {
        case CurveSolverStatus::Converged:
            return "converged";
        case CurveSolverStatus::NotConverged:
            return "not converged";
        case CurveSolverStatus::Diverged:
            return "diverged";
        case CurveSolverStatus::InvalidInput:
            return "invalid input";
        }
        return "unknown";
    }

    void CurveSolver::endPoseAndJacobian(double p0, double p1, double p2, double p3, double sf, double pose[3],
                                         double jacobian[9])
    {
        const auto abc = CubicCurvatureCurve::knotsToUnitCoefficients({p0, p1, p2, p3});
        // Theta(u) = sf * (p0 u + A u^2/2 + B u^3/3 + C u^4/4), u = s/sf.
        const double t1 = sf * p0, t2 = sf * abc[0] / 2.0, t3 = sf * abc[1] / 3.0, t4 = sf * abc[2] / 4.0;
        const double maxKnot = std::max({std::abs(p0), std::abs(p1), std::abs(p2), std::abs(p3)});
        const int n = detail::panelCount(sf, maxKnot);
        const double h = 1.0 / n;
        double ic = 0, is = 0, its = 0, itc = 0, is1 = 0, is2 = 0, ic1 = 0, ic2 = 0;
        for (int p = 0; p < n; ++p)
        {
            for (std::size_t i = 0; i < detail::GaussLegendre8::nodes.size(); ++i)
            {
                const double u = (p + detail::GaussLegendre8::nodes[i]) * h;
                const double w = h * detail::GaussLegendre8::weights[i];
                const double u2 = u * u;
                const double th = u * (t1 + u * (t2 + u * (t3 + u * t4)));
                // W_k(u) = int_0^u dkappa/dp_k: how the heading at u moves with knot k (per unit sf).
                const double w1 = u2 * (4.5 - 7.5 * u + 3.375 * u2);
                const double w2 = u2 * (-2.25 + 6.0 * u - 3.375 * u2);
                const double cs = w * std::cos(th), sn = w * std::sin(th);
                ic += cs;
                is += sn;
                its += th * sn;
                itc += th * cs;
                is1 += w1 * sn;
                is2 += w2 * sn;
                ic1 += w1 * cs;
                ic2 += w2 * cs;
            }
        }
        const double mean = (p0 + 3.0 * p1 + 3.0 * p2 + p3) / 8.0; // Simpson's 3/8: exact for a cubic
        pose[0] = sf * ic;
        pose[1] = sf * is;
        pose[2] = sf * mean;
        const double sf2 = sf * sf;
        jacobian[0] = -sf2 * is1;
        jacobian[1] = -sf2 * is2;
        jacobian[2] = ic - its; // d/dsf of sf * int cos(Theta) du, Theta proportional to sf
        jacobian[3] = sf2 * ic1;
        jacobian[4] = sf2 * ic2;
        jacobian[5] = is + itc;
        jacobian[6] = 0.375 * sf;
        jacobian[7] = 0.375 * sf;
        jacobian[8] = mean;
    }

    void CurveSolver::initialGuess(double kappa0, double kappaF, double dx, double dy, double dtheta, double guess[3])
    {
        const double d = std::hypot(dx, dy);
        const double beta = std::atan2(dy, dx);
        // Length: small-angle arc length of a heading profile from -beta to dtheta - beta about the chord
        // (exact to second order for a circular arc), never below the chord.
        const double f0 = -beta, f1 = dtheta - beta;
        const double sf = d * (1.0 + (f0 * f0 + f0 * f1 + f1 * f1) / 6.0);
        // Knots: the end heading exactly (sf (p0 + 3 p1 + 3 p2 + p3)/8 = dtheta) and the chord condition
        // int_0^sf theta ds = beta sf, i.e. sf (13 p0 + 36 p1 + 9 p2 + 2 p3)/120 = beta.
        const double r1 = 120.0 * beta / sf - 13.0 * kappa0 - 2.0 * kappaF; // = 36 p1 + 9 p2
        const double r2 = 8.0 * dtheta / sf - kappa0 - kappaF;              // = 3 p1 + 3 p2
        guess[0] = (r1 - 3.0 * r2) / 27.0;
        guess[1] = r2 / 3.0 - guess[0];
        guess[2] = sf;
    }

    CurveSolverResult CurveSolver::solve(double kappa0, double kappaF, double dx, double dy, double dtheta) const
    {
        CurveSolverResult result;
        const double in[5] = {kappa0, kappaF, dx, dy, dtheta};
        const double d = std::hypot(dx, dy);
        if (!allFinite(in, 5) || !(d > 1e-9) || std::abs(dtheta) > PI + 1e-12)
            return result; // InvalidInput with a straight 1 m curve

        const double target[3] = {dx, dy, dtheta};
        const double headWeight = std::max(d, 1e-3); // heading error counts as an arc of radius d
        auto evaluate = [&](Iterate &it)
        {
            endPoseAndJacobian(kappa0, it.q[0], it.q[1], kappaF, it.q[2], it.pose, it.J);
            const double ex = it.pose[0] - target[0], ey = it.pose[1] - target[1], et = it.pose[2] - target[2];
            it.posErr = std::hypot(ex, ey);
            it.headErr = std::abs(et);
            it.merit = ex * ex + ey * ey + headWeight * headWeight * et * et;
            return std::isfinite(it.merit) && allFinite(it.J, 9);
        };

        Iterate cur;
        initialGuess(kappa0, kappaF, dx, dy, dtheta, cur.q);
        CurveSolverStatus status = CurveSolverStatus::NotConverged;
        int iter = 0;
        if (!allFinite(cur.q, 3) || !(cur.q[2] > 0.0) || !evaluate(cur))
            status = CurveSolverStatus::Diverged;
        else
        {
            for (;; ++iter)
            {
                if (cur.posErr <= options_.positionTolerance && cur.headErr <= options_.headingTolerance)
                {
                    status = CurveSolverStatus::Converged;
                    break;
                }
                if (iter >= options_.maxIterations)
                    break;
                const double r[3] = {target[0] - cur.pose[0], target[1] - cur.pose[1], target[2] - cur.pose[2]};
                double step[3];
                if (!solve3(cur.J, r, step))
                {
                    status = CurveSolverStatus::Diverged;
                    break;
                }
                double alpha = 1.0;
                const double minSf = options_.minLengthRatio * cur.q[2];
                if (cur.q[2] + step[2] < minSf)
                    alpha = (cur.q[2] - minSf) / -step[2];
                bool accepted = false;
                Iterate trial;
                for (int k = 0; k <= options_.maxBacktracks; ++k, alpha *= 0.5)
                {
                    for (int j = 0; j < 3; ++j)
                        trial.q[j] = cur.q[j] + alpha * step[j];
                    if (!allFinite(trial.q, 3) || !(trial.q[2] > 0.0) || !evaluate(trial))
                        continue;
                    if (trial.merit < (1.0 - 1e-4 * alpha) * cur.merit)
                    {
                        accepted = true;
                        break;
                    }
                }
                if (!accepted)
                    break; // no descent: NotConverged
                cur = trial;
                if (cur.q[2] > options_.maxLengthRatio * d)
                {
                    status = CurveSolverStatus::Diverged;
                    ++iter;
                    break;
                }
            }
        }

        result.iterations = iter;
        // A finite state was kept at every accepted step, so the last iterate is a valid curve.
        if (allFinite(cur.q, 3) && cur.q[2] > 0.0)
        {
            result.curve = CubicCurvatureCurve::fromKnots(kappa0, cur.q[0], cur.q[1], kappaF, cur.q[2]);
            result.positionError = std::isfinite(cur.posErr) ? cur.posErr : INF;
            result.headingError = std::isfinite(cur.headErr) ? cur.headErr : INF;
            result.withinCurvatureLimit =
                result.curve.maxAbsCurvature() <= options_.maxCurvature * (1.0 + LIMIT_SLACK) + LIMIT_SLACK;
            result.withinCurvatureRateLimit =
                result.curve.maxAbsCurvatureRate() <= options_.maxCurvatureRate * (1.0 + LIMIT_SLACK) + LIMIT_SLACK;
        }
        else
            status = CurveSolverStatus::Diverged;
        result.status = status;
        return result;
    }
} // namespace lastmile
