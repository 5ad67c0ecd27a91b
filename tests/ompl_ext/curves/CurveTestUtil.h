#pragma once

#include <cmath>

#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile::test
{
    /**
     * \brief Independent oracle: end pose of \e curve by composite Simpson with \e steps intervals
     * (heading from the polynomial coefficients evaluated directly, no shared quadrature code).
     */
    inline Pose2 simpsonEndPose(const CubicCurvatureCurve &curve, int steps = 4000)
    {
        const double L = curve.length(), h = L / steps;
        const auto theta = [&](double s) {
            return curve.kappa0() * s + curve.a() * s * s / 2 + curve.b() * s * s * s / 3 +
                   curve.c() * s * s * s * s / 4;
        };
        double x = 0, y = 0;
        for (int i = 0; i <= steps; ++i)
        {
            const double w = (i == 0 || i == steps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            const double t = theta(i * h);
            x += w * std::cos(t);
            y += w * std::sin(t);
        }
        return Pose2{x * h / 3, y * h / 3, theta(L)};
    }
} // namespace lastmile::test
