#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace lastmile::detail
{
    /** \brief 8-point Gauss-Legendre rule on [0, 1] (exact for polynomials up to degree 15). */
    struct GaussLegendre8
    {
        static constexpr std::size_t size = 8;
        static constexpr std::array<double, 8> nodes = {0.5 - 0.5 * 0.9602898564975363, 0.5 - 0.5 * 0.7966664774136267,
                                                        0.5 - 0.5 * 0.5255324099163290, 0.5 - 0.5 * 0.1834346424956498,
                                                        0.5 + 0.5 * 0.1834346424956498, 0.5 + 0.5 * 0.5255324099163290,
                                                        0.5 + 0.5 * 0.7966664774136267, 0.5 + 0.5 * 0.9602898564975363};
        static constexpr std::array<double, 8> weights = {
            0.5 * 0.1012285362903763, 0.5 * 0.2223810344533745, 0.5 * 0.3137066458778873, 0.5 * 0.3626837833783620,
            0.5 * 0.3626837833783620, 0.5 * 0.3137066458778873, 0.5 * 0.2223810344533745, 0.5 * 0.1012285362903763};
    };

    /**
     * \brief Largest (length x max |curvature knot|) one 8-point panel may span. Measured against a
     * 200000-step Simpson reference on curves with random knots: a panel within this bound
     * integrates cos(theta) to about 1e-10 m even when the cubic wiggles hard (0.6 gave 4e-9 m).
     */
    constexpr double MAX_PANEL_TURN = 0.45;
    /** \brief Longest panel (m), a safety net for nearly straight long curves. */
    constexpr double MAX_PANEL_LENGTH = 20.0;
    /** \brief Panel cap: beyond this the curve is a spiral no vehicle drives. */
    constexpr int MAX_PANELS = 512;

    /** \brief Panels for a stretch of \e length m whose four curvature knots are at most \e maxAbsKnot. */
    inline int panelCount(double length, double maxAbsKnot)
    {
        const double n = std::max(length * maxAbsKnot / MAX_PANEL_TURN, length / MAX_PANEL_LENGTH);
        if (!(n < MAX_PANELS)) // also catches NaN
            return MAX_PANELS;
        return std::max(1, static_cast<int>(std::ceil(n)));
    }
} // namespace lastmile::detail
