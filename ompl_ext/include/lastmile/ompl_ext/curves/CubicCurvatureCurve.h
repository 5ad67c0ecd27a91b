#pragma once

#include <array>
#include <vector>

#include "lastmile/core/PathNode.h"
#include "lastmile/core/Pose2.h"

namespace lastmile
{
    /**
     * \brief A cubic-curvature curve kappa(s) = kappa0 + a s + b s^2 + c s^3 on [0, s_f], expressed in
     * the frame of its start pose (the curve starts at (0, 0, 0)).
     *
     * The heading theta(s) = kappa0 s + a s^2/2 + b s^3/3 + c s^4/4 is exact; x and y are integrated by
     * composite 8-point Gauss-Legendre with panels chosen from the length and the curvature knots
     * (panel length x max |knot| <= 0.45), which keeps the position error below about 1e-8 m over a
     * 10 m curve even for strongly wiggling curvature (the requirement is 1e-6 m). The curve is a small value type (no
     * heap).
     */
    class CubicCurvatureCurve
    {
    public:
        /** \brief A straight 1 m segment. */
        CubicCurvatureCurve() = default;

        /**
         * \brief From polynomial coefficients and length \e length (s_f).
         * \throws std::invalid_argument when a value is not finite or \e length <= 0
         */
        CubicCurvatureCurve(double kappa0, double a, double b, double c, double length);

        /**
         * \brief From the curvature knots p0 = kappa(0), p1 = kappa(s_f/3), p2 = kappa(2 s_f/3),
         * p3 = kappa(s_f) and the length. \throws std::invalid_argument as the constructor
         */
        static CubicCurvatureCurve fromKnots(double p0, double p1, double p2, double p3, double length);

        /** \brief Polynomial coefficients (A, B, C) in u = s/s_f of the cubic through knots \e p. */
        static std::array<double, 3> knotsToUnitCoefficients(const std::array<double, 4> &p);

        double length() const { return length_; }
        double kappa0() const { return kappa0_; }
        double a() const { return a_; }
        double b() const { return b_; }
        double c() const { return c_; }

        /** \brief The knots kappa(0), kappa(s_f/3), kappa(2 s_f/3), kappa(s_f). */
        std::array<double, 4> knots() const;

        /** \brief Curvature at arc length \e s (s is clamped to [0, s_f]). */
        double kappaAt(double s) const;
        /** \brief dkappa/ds at \e s (clamped). */
        double curvatureRateAt(double s) const;
        /** \brief Heading at \e s (clamped), exact, not wrapped. */
        double headingAt(double s) const;
        /** \brief Pose at \e s (clamped) in the start frame; theta not wrapped. */
        Pose2 poseAt(double s) const;
        /** \brief poseAt(length()). */
        Pose2 endPose() const;

        /**
         * \brief Dense samples from s = 0 to s = s_f, consecutive samples at most \e spacing apart
         * (evenly spaced, both ends included); PathNode::s is the arc length along this curve.
         * \throws std::invalid_argument when spacing is not a positive finite number
         */
        std::vector<PathNode> sample(double spacing) const;

        /** \brief max |kappa(s)| over [0, s_f], exact (endpoints and the cubic's stationary points). */
        double maxAbsCurvature() const;
        /** \brief max |dkappa/ds| over [0, s_f], exact (endpoints and the vertex of the quadratic). */
        double maxAbsCurvatureRate() const;

        /**
         * \brief The same geometric curve driven from its end back to its start: in the frame of the end
         * pose turned by pi, kappa_rev(s) = -kappa(s_f - s). Its end pose is this curve's start pose
         * seen from that flipped end frame. The planner's goal tree uses it: extend a flipped node
         * (theta + pi, -kappa) with a table curve, flip the result back, and the forward edge is the
         * table curve reversed.
         */
        CubicCurvatureCurve reversed() const;

        /**
         * \brief The piece of this curve between arc lengths \e s0 < \e s1, expressed in the frame of
         * poseAt(s0): the planner splits long connection curves into pieces shorter than the car.
         * \throws std::invalid_argument unless 0 <= s0 < s1 <= length()
         */
        CubicCurvatureCurve subCurve(double s0, double s1) const;

        /** \brief Mirror image about the x-axis: (x, -y, -theta), all curvatures negated. */
        CubicCurvatureCurve mirrored() const;

    private:
        /** \brief Adds the displacement from s0 to s1 to (x, y), by composite Gauss-Legendre. */
        void integratePosition(double s0, double s1, double &x, double &y) const;
        /** \brief Largest |kappa| at the four equispaced knots of [s0, s1] (drives the panel count). */
        double absKappaBound(double s0, double s1) const;

        double kappa0_{0.0};
        double a_{0.0};
        double b_{0.0};
        double c_{0.0};
        double length_{1.0};
    };
} // namespace lastmile
