#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "GaussLegendre.h"

namespace lastmile
{
    namespace
    {
        void requireFinite(double v, const char *what)
        {
            if (!std::isfinite(v))
                throw std::invalid_argument(std::string("CubicCurvatureCurve: ") + what + " is not finite");
        }
    } // namespace

    CubicCurvatureCurve::CubicCurvatureCurve(double kappa0, double a, double b, double c, double length)
        : kappa0_(kappa0), a_(a), b_(b), c_(c), length_(length)
    {
        requireFinite(kappa0, "kappa0");
        requireFinite(a, "coefficient a");
        requireFinite(b, "coefficient b");
        requireFinite(c, "coefficient c");
        requireFinite(length, "length");
        if (!(length > 0.0))
            throw std::invalid_argument("CubicCurvatureCurve: length must be > 0, got " + std::to_string(length));
    }

    std::array<double, 3> CubicCurvatureCurve::knotsToUnitCoefficients(const std::array<double, 4> &p)
    {
        // Lagrange interpolation at u = 0, 1/3, 2/3, 1 written in the monomial basis of u.
        return {0.5 * (-11.0 * p[0] + 18.0 * p[1] - 9.0 * p[2] + 2.0 * p[3]),
                4.5 * (2.0 * p[0] - 5.0 * p[1] + 4.0 * p[2] - p[3]), -4.5 * (p[0] - 3.0 * p[1] + 3.0 * p[2] - p[3])};
    }

    CubicCurvatureCurve CubicCurvatureCurve::fromKnots(double p0, double p1, double p2, double p3, double length)
    {
        requireFinite(length, "length");
        if (!(length > 0.0))
            throw std::invalid_argument("CubicCurvatureCurve: length must be > 0, got " + std::to_string(length));
        const auto abc = knotsToUnitCoefficients({p0, p1, p2, p3});
        return CubicCurvatureCurve(p0, abc[0] / length, abc[1] / (length * length), abc[2] / (length * length * length),
                                   length);
    }

    std::array<double, 4> CubicCurvatureCurve::knots() const
    {
        return {kappa0_, kappaAt(length_ / 3.0), kappaAt(2.0 * length_ / 3.0), kappaAt(length_)};
    }

    double CubicCurvatureCurve::kappaAt(double s) const
    {
        s = std::clamp(s, 0.0, length_);
        return kappa0_ + s * (a_ + s * (b_ + s * c_));
    }

    double CubicCurvatureCurve::curvatureRateAt(double s) const
    {
        s = std::clamp(s, 0.0, length_);
        return a_ + s * (2.0 * b_ + s * 3.0 * c_);
    }

    double CubicCurvatureCurve::headingAt(double s) const
    {
        s = std::clamp(s, 0.0, length_);
        return s * (kappa0_ + s * (a_ / 2.0 + s * (b_ / 3.0 + s * c_ / 4.0)));
    }

    double CubicCurvatureCurve::absKappaBound(double s0, double s1) const
    {
        double m = 0.0;
        for (int i = 0; i < 4; ++i)
            m = std::max(m, std::abs(kappaAt(s0 + (s1 - s0) * i / 3.0)));
        return m;
    }

    void CubicCurvatureCurve::integratePosition(double s0, double s1, double &x, double &y) const
    {
        const double span = s1 - s0;
        if (!(span > 0.0))
            return;
        const int n = detail::panelCount(span, absKappaBound(s0, s1));
        const double h = span / n;
        for (int p = 0; p < n; ++p)
        {
            const double base = s0 + p * h;
            for (std::size_t i = 0; i < detail::GaussLegendre8::nodes.size(); ++i)
            {
                const double th = headingAt(base + h * detail::GaussLegendre8::nodes[i]);
                const double w = h * detail::GaussLegendre8::weights[i];
                x += w * std::cos(th);
                y += w * std::sin(th);
            }
        }
    }

    Pose2 CubicCurvatureCurve::poseAt(double s) const
    {
        s = std::clamp(s, 0.0, length_);
        Pose2 p;
        integratePosition(0.0, s, p.x, p.y);
        p.theta = headingAt(s);
        return p;
    }

    Pose2 CubicCurvatureCurve::endPose() const
    {
        return poseAt(length_);
    }

    std::vector<PathNode> CubicCurvatureCurve::sample(double spacing) const
    {
        if (!(spacing > 0.0) || !std::isfinite(spacing))
            throw std::invalid_argument("CubicCurvatureCurve::sample: spacing must be a positive finite number");
        const double steps = std::ceil(length_ / spacing);
        if (!(steps < 1e8))
            throw std::invalid_argument("CubicCurvatureCurve::sample: spacing too small for a curve of length " +
                                        std::to_string(length_));
        const int n = std::max(1, static_cast<int>(steps));
        std::vector<PathNode> out;
        out.reserve(static_cast<std::size_t>(n) + 1);
        double x = 0.0, y = 0.0, prev = 0.0;
        for (int i = 0; i <= n; ++i)
        {
            // Integrate step by step: each step is one short, accurate stretch.
            const double s = (i == n) ? length_ : length_ * i / n;
            integratePosition(prev, s, x, y);
            prev = s;
            PathNode node;
            node.pose = Pose2{x, y, headingAt(s)};
            node.kappa = kappaAt(s);
            node.s = s;
            out.push_back(node);
        }
        return out;
    }

    double CubicCurvatureCurve::maxAbsCurvature() const
    {
        double m = std::max(std::abs(kappaAt(0.0)), std::abs(kappaAt(length_)));
        // Stationary points: a + 2 b s + 3 c s^2 = 0.
        const double qa = 3.0 * c_, qb = 2.0 * b_, qc = a_;
        auto consider = [&](double s)
        {
            if (s > 0.0 && s < length_)
                m = std::max(m, std::abs(kappaAt(s)));
        };
        if (qa == 0.0)
        {
            if (qb != 0.0)
                consider(-qc / qb);
        }
        else
        {
            const double disc = qb * qb - 4.0 * qa * qc;
            if (disc >= 0.0)
            {
                // Numerically stable pair of roots.
                const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
                consider(q / qa);
                if (q != 0.0)
                    consider(qc / q);
            }
        }
        return m;
    }

    double CubicCurvatureCurve::maxAbsCurvatureRate() const
    {
        double m = std::max(std::abs(curvatureRateAt(0.0)), std::abs(curvatureRateAt(length_)));
        if (c_ != 0.0)
        {
            const double s = -b_ / (3.0 * c_);
            if (s > 0.0 && s < length_)
                m = std::max(m, std::abs(curvatureRateAt(s)));
        }
        return m;
    }

    CubicCurvatureCurve CubicCurvatureCurve::reversed() const
    {
        // -kappa(L - s) expanded in powers of s.
        const double L = length_;
        const double k0 = kappa0_ + L * (a_ + L * (b_ + L * c_));
        const double k1 = -(a_ + L * (2.0 * b_ + 3.0 * c_ * L));
        const double k2 = b_ + 3.0 * c_ * L;
        const double k3 = -c_;
        return CubicCurvatureCurve(-k0, -k1, -k2, -k3, L);
    }

    CubicCurvatureCurve CubicCurvatureCurve::subCurve(double s0, double s1) const
    {
        if (!(s0 >= 0.0 && s0 < s1 && s1 <= length_))
            throw std::invalid_argument("CubicCurvatureCurve::subCurve: need 0 <= s0 < s1 <= length");
        // kappa(s0 + u) expanded in powers of u (Taylor at s0 is exact for a cubic).
        const double k0 = kappaAt(s0);
        const double k1 = a_ + s0 * (2.0 * b_ + 3.0 * c_ * s0);
        const double k2 = b_ + 3.0 * c_ * s0;
        return CubicCurvatureCurve(k0, k1, k2, c_, s1 - s0);
    }

    CubicCurvatureCurve CubicCurvatureCurve::mirrored() const
    {
        return CubicCurvatureCurve(-kappa0_, -a_, -b_, -c_, length_);
    }
} // namespace lastmile
