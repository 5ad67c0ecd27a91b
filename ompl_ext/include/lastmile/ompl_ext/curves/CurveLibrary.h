#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lastmile/core/VehicleParams.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"
#include "lastmile/ompl_ext/curves/CurveLibraryConfig.h"

namespace lastmile
{
    /**
     * \brief One curve of the library: the paper's [r, a, b, c, s_f, dx, dy, dtheta, beta] plus its
     * start and end curvatures and grid indices. (dx, dy, dtheta) is the curve's own end pose
     * (integrated from the coefficients), so chaining entries reproduces the curves exactly.
     */
    struct CurveEntry
    {
        double r{0.0};      ///< grid distance of the end position, m
        double beta{0.0};   ///< grid azimuth of the end position, rad
        double kappa0{0.0}; ///< start curvature (a curvature level), 1/m
        double kappaF{0.0}; ///< end curvature (a curvature level), 1/m
        double a{0.0};
        double b{0.0};
        double c{0.0};
        double sf{0.0}; ///< length, m
        double dx{0.0};
        double dy{0.0};
        double dtheta{0.0};
        std::uint8_t startLevel{0};
        std::uint8_t endLevel{0};
        std::uint8_t radiusIndex{0};
        std::uint8_t azimuthIndex{0};
        std::uint8_t headingIndex{0};

        /** \brief The curve, in the frame of the node it starts from. */
        CubicCurvatureCurve curve() const { return CubicCurvatureCurve(kappa0, a, b, c, sf); }
    };

    /** \brief A contiguous run of entries [begin, end) of a CurveLibrary, by index. */
    struct CurveEntryRange
    {
        std::size_t begin{0};
        std::size_t end{0};
        std::size_t size() const { return end - begin; }
        bool empty() const { return begin == end; }
    };

    /**
     * \brief The paper's lookup table of cubic-curvature curves for one vehicle.
     *
     * Entries are sorted by (start level, radius index, azimuth index, heading index, end level), so
     * each grid cell (start level, r, beta) is a contiguous range. lookup() clamps r to
     * [r_min, r_max] and beta to the azimuth span of that level and ring (the paper's clamp), rounds
     * them to the nearest grid point and returns that cell's range in O(1); a cell
     * without feasible curves is redirected (precomputed) to the nearest non-empty cell of the same
     * start level (first along beta on the same ring, ties towards beta = 0; then the nearest ring).
     * Only entries that converged, respect |kappa| <= kmax and |dkappa/ds| <= the rate limit over the
     * whole curve, and are shorter than config.maxLength are kept.
     */
    class CurveLibrary
    {
    public:
        /**
         * \brief Solve every grid cell for \e vehicle.
         * \throws std::invalid_argument naming a bad vehicle or config field
         */
        static CurveLibrary generate(const VehicleParams &vehicle, const CurveLibraryConfig &config);

        /** \brief generate() with CurveLibraryConfig::defaultsFor(vehicle). */
        static CurveLibrary generate(const VehicleParams &vehicle);

        /**
         * \brief Wrap already computed entries (used by the file loader). The grid fields of each entry
         * (r, beta, kappa0, kappaF) are recomputed from its indices.
         * \throws std::invalid_argument when an index is out of the grid or the order is wrong
         */
        CurveLibrary(const VehicleParams &vehicle, const CurveLibraryConfig &config, std::vector<CurveEntry> entries);

        const VehicleParams &vehicle() const { return vehicle_; }
        const CurveLibraryConfig &config() const { return config_; }

        std::size_t size() const { return entries_.size(); }
        const CurveEntry &entry(std::size_t index) const { return entries_.at(index); }
        /** \brief All entries, in cell order (iterate with a range-for). */
        const std::vector<CurveEntry> &entries() const { return entries_; }

        int curvatureLevelCount() const { return config_.curvatureLevelCount; }
        /** \brief Curvature of level \e i: kmax (2i - (n-1))/(n-1), exactly 0 in the middle. */
        double curvatureLevel(int i) const;
        /** \brief The level nearest to \e kappa (clamped to [-kmax, kmax]); 0's level for NaN. */
        int nearestCurvatureLevel(double kappa) const;
        /** \brief The level whose curvature equals \e kappa within 1e-9, or -1. */
        int exactCurvatureLevel(double kappa) const;

        /** \brief Radius of ring \e i, m. */
        double radius(int i) const;
        /** \brief The azimuth span [lo, hi] of start \e level on ring \e radiusIndex (see CurveLibraryConfig). */
        void azimuthRange(int level, int radiusIndex, double &lo, double &hi) const;
        /** \brief Azimuth \e j of start \e level on ring \e radiusIndex, rad. */
        double azimuth(int level, int radiusIndex, int j) const;
        /** \brief End-heading offset \e k on ring \e radiusIndex, rad. */
        double headingOffset(int radiusIndex, int k) const;
        /**
         * \brief First-order "natural" end heading of a curve from kappa0 to kappaF ending at distance r,
         * azimuth beta: the quadratic-curvature curve with int theta ds = beta r, heading at its end.
         */
        static double naturalHeading(double kappa0, double kappaF, double r, double beta);

        /** \brief Entries of the cell nearest to (r, beta) for start \e level (clamped, redirected when empty). */
        CurveEntryRange lookup(int level, double r, double beta) const;
        /** \brief All entries that start at curvature level \e level (contiguous: entries are sorted by level first).
         */
        CurveEntryRange levelEntries(int level) const;
        /** \brief Entries of exactly this cell (may be empty). */
        CurveEntryRange cell(int level, int radiusIndex, int azimuthIndex) const;

        /** \brief Grid fields of \e e recomputed from its indices (the loader uses it). */
        void fillGridFields(CurveEntry &e) const;

    private:
        CurveLibrary(const VehicleParams &vehicle, const CurveLibraryConfig &config);
        std::size_t cellIndex(int level, int radiusIndex, int azimuthIndex) const;
        void buildIndex();
        void redirectEmptyCells();

        VehicleParams vehicle_;
        CurveLibraryConfig config_;
        std::vector<CurveEntry> entries_;
        std::vector<CurveEntryRange> cells_;  ///< exact contents of each cell
        std::vector<std::uint32_t> redirect_; ///< cell -> nearest non-empty cell (itself when non-empty)
    };

    /** \brief Throws std::invalid_argument when \e vehicle cannot have a curve library (names the field). */
    void validateCurveVehicle(const VehicleParams &vehicle);
} // namespace lastmile
