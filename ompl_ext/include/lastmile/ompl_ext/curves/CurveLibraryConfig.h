#pragma once

#include "lastmile/core/VehicleParams.h"

namespace lastmile
{
    /**
     * \brief The grid of a curve library (the paper's lookup table), in the frame of the node it extends.
     *
     * Start and end curvatures are curvatureLevelCount evenly spaced levels in [-kmax, kmax] (odd, so
     * 0 is a level). For start level kappa0 and ring r (radiusCount rings in [minRadius, maxRadius]),
     * the azimuth grid is azimuthCount points spanning what a curve of length about r can reach while
     * its curvature changes by at most dk = min(2 kmax, curvatureChangeMargin * rate * r): to first
     * order a linear-curvature curve from kappa0 to kappaF ends at beta = r (kappa0/3 + kappaF/6), so
     * beta in [r (kappa0/3 + kLo/6), r (kappa0/3 + kHi/6)] with [kLo, kHi] = [kappa0 - dk, kappa0 + dk]
     * clipped to [-kmax, kmax]. A fixed azimuth box would be mostly infeasible for short curves.
     * For each end position and end level, end headings are the "natural" heading (that of the
     * quadratic-curvature curve meeting kappa0, kappaF and the chord, to first order) plus
     * headingCount offsets evenly in [-s, s], s = headingSpread * r / maxRadius.
     */
    struct CurveLibraryConfig
    {
        double minRadius{1.0};             ///< m
        double maxRadius{3.0};             ///< m
        int radiusCount{5};                ///< rings of end positions
        int azimuthCount{9};               ///< end positions per ring and start level
        double headingSpread{0.05};        ///< rad, largest end-heading offset (on the outer ring)
        int headingCount{3};               ///< end headings per end position and end level
        int curvatureLevelCount{9};        ///< odd; start and end curvature levels in [-kmax, kmax]
        double curvatureChangeMargin{0.8}; ///< fraction of rate * r used to size the azimuth span
        /** \brief Entries must be strictly shorter than this, m (the timing layer relies on s_f < car length). */
        double maxLength{4.0};

        /**
         * \brief Defaults derived from \e vehicle (length L): r in [L/4, 3L/4] on 5 rings, 9 azimuths,
         * 3 end headings within +-0.05 rad on the outer ring, 9 curvature levels, margin 0.8,
         * maxLength = L (curves shorter than the car).
         */
        static CurveLibraryConfig defaultsFor(const VehicleParams &vehicle);

        /** \brief Throws std::invalid_argument naming the first bad field. */
        void validate() const;

        /** \brief Field-by-field exact equality. */
        bool operator==(const CurveLibraryConfig &other) const;
        bool operator!=(const CurveLibraryConfig &other) const { return !(*this == other); }
    };
} // namespace lastmile
