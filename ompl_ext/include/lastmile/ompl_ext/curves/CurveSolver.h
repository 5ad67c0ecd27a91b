#pragma once

#include <limits>

#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    /** \brief Options of CurveSolver; the defaults suit the planner's online connections. */
    struct CurveSolverOptions
    {
        /** \brief Converged when the end position is within this distance of the target, m. */
        double positionTolerance{1e-8};
        /** \brief ... and the end heading within this angle of the target, rad. */
        double headingTolerance{1e-8};
        /** \brief Newton iterations before giving up (4-6 are typical). */
        int maxIterations{30};
        /** \brief Step halvings per iteration in the backtracking line search. */
        int maxBacktracks{12};
        /** \brief A step may shrink s_f to no less than this fraction of its current value. */
        double minLengthRatio{0.25};
        /** \brief Give up when s_f exceeds this multiple of the straight-line distance (a loop). */
        double maxLengthRatio{6.0};
        /** \brief Limits reported by CurveSolverResult's flags (not enforced by the solve). */
        double maxCurvature{std::numeric_limits<double>::infinity()};
        double maxCurvatureRate{std::numeric_limits<double>::infinity()};
    };

    /** \brief Outcome of a solve. */
    enum class CurveSolverStatus
    {
        Converged,    ///< the curve ends at the target within the tolerances
        NotConverged, ///< iteration limit reached or no descent possible
        Diverged,     ///< the iterate left the valid region (s_f collapsing, a loop, a singular Jacobian)
        InvalidInput, ///< a non-finite input, a target at the start point, or |dtheta| > pi
    };

    /** \brief Human-readable name of a status. */
    const char *toString(CurveSolverStatus status);

    /**
     * \brief Result of CurveSolver::solve(). \e curve is always a valid curve (finite, s_f > 0): the
     * solution when converged, otherwise the last iterate (or a straight 1 m segment for invalid input).
     */
    struct CurveSolverResult
    {
        CurveSolverStatus status{CurveSolverStatus::InvalidInput};
        CubicCurvatureCurve curve;
        int iterations{0};
        double positionError{std::numeric_limits<double>::infinity()}; ///< m, at the final iterate
        double headingError{std::numeric_limits<double>::infinity()};  ///< rad
        bool withinCurvatureLimit{false};     ///< max |kappa| <= options.maxCurvature over the whole curve
        bool withinCurvatureRateLimit{false}; ///< max |dkappa/ds| <= options.maxCurvatureRate

        bool converged() const { return status == CurveSolverStatus::Converged; }
        /** \brief Converged and within both limits. */
        bool feasible() const { return converged() && withinCurvatureLimit && withinCurvatureRateLimit; }
    };

    /**
     * \brief The cubic-curvature boundary-value problem: given kappa0, kappa_f and a target pose
     * (dx, dy, dtheta) in the start frame, find kappa(s) = kappa0 + a s + b s^2 + c s^3 and s_f.
     *
     * Unknowns are the inner curvature knots p1 = kappa(s_f/3), p2 = kappa(2 s_f/3) and s_f (a
     * well-conditioned parametrisation). The initial guess takes Nagy and Kelly's length
     * s_f = d (dtheta^2/5 + 1) + 2|dtheta|/5 and knots that meet the end heading exactly and keep the
     * curve on the chord to first order (int theta ds = beta s_f). Newton steps use the analytic
     * Jacobian computed by the same Gauss-Legendre quadrature as the residual, with a backtracking
     * line search on the residual norm and a guard that keeps s_f positive. dtheta is taken
     * literally (not wrapped). No heap allocation.
     */
    class CurveSolver
    {
    public:
        explicit CurveSolver(const CurveSolverOptions &options = CurveSolverOptions()) : options_(options) {}

        const CurveSolverOptions &options() const { return options_; }

        /** \brief Solve; never throws, never returns NaN or s_f <= 0. */
        CurveSolverResult solve(double kappa0, double kappaF, double dx, double dy, double dtheta) const;

        /**
         * \brief End pose (x, y, theta) of the knot curve (p0, p1, p2, p3, sf) and its Jacobian with
         * respect to (p1, p2, sf), row-major 3x3 (rows x, y, theta). Exposed for tests.
         */
        static void endPoseAndJacobian(double p0, double p1, double p2, double p3, double sf, double pose[3],
                                       double jacobian[9]);

        /** \brief The initial guess (p1, p2, sf) for a target. Exposed for tests. */
        static void initialGuess(double kappa0, double kappaF, double dx, double dy, double dtheta, double guess[3]);

    private:
        CurveSolverOptions options_;
    };
} // namespace lastmile
