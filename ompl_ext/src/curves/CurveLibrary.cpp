#include "lastmile/ompl_ext/curves/CurveLibrary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "lastmile/ompl_ext/curves/CurveSolver.h"

namespace lastmile
{
    namespace
    {
        /** Point i of n evenly spaced points in [lo, hi]; one point means lo. */
        double gridPoint(double lo, double hi, int i, int n)
        {
            return n <= 1 ? lo : lo + (hi - lo) * i / (n - 1);
        }

        /** Point i of n evenly spaced points in [-half, half], exactly 0 in the middle of an odd count. */
        double symmetricPoint(double half, int i, int n)
        {
            return n <= 1 ? 0.0 : half * (2 * i - (n - 1)) / (n - 1);
        }

        /** Nearest grid index of v in n points over [lo, hi], v clamped. */
        int nearestIndex(double v, double lo, double hi, int n)
        {
            if (n <= 1 || !(hi > lo) || !(v > lo))
                return 0; // also NaN
            if (v >= hi)
                return n - 1;
            return std::clamp(static_cast<int>(std::lround((v - lo) / (hi - lo) * (n - 1))), 0, n - 1);
        }

        auto cellKey(const CurveEntry &e)
        {
            return std::make_tuple(e.startLevel, e.radiusIndex, e.azimuthIndex, e.headingIndex, e.endLevel);
        }
    } // namespace

    void validateCurveVehicle(const VehicleParams &v)
    {
        if (!std::isfinite(v.length) || !(v.length > 0.0))
            throw std::invalid_argument("vehicle length must be a positive number");
        if (!std::isfinite(v.maxCurvature) || !(v.maxCurvature > 0.0))
            throw std::invalid_argument("vehicle max_curvature must be a positive number");
        if (std::isnan(v.maxCurvatureRate) || !(v.maxCurvatureRate > 0.0))
            throw std::invalid_argument("vehicle max_curvature_rate must be positive (or unbounded)");
    }

    CurveLibrary::CurveLibrary(const VehicleParams &vehicle, const CurveLibraryConfig &config)
        : vehicle_(vehicle), config_(config)
    {
        validateCurveVehicle(vehicle);
        config.validate();
    }

    CurveLibrary::CurveLibrary(const VehicleParams &vehicle, const CurveLibraryConfig &config,
                               std::vector<CurveEntry> entries)
        : CurveLibrary(vehicle, config)
    {
        entries_ = std::move(entries);
        for (std::size_t i = 0; i < entries_.size(); ++i)
        {
            CurveEntry &e = entries_[i];
            if (e.startLevel >= config_.curvatureLevelCount || e.endLevel >= config_.curvatureLevelCount ||
                e.radiusIndex >= config_.radiusCount || e.azimuthIndex >= config_.azimuthCount ||
                e.headingIndex >= config_.headingCount)
                throw std::invalid_argument("curve library entry " + std::to_string(i) + ": grid index out of range");
            if (i > 0 && !(cellKey(entries_[i - 1]) < cellKey(e)))
                throw std::invalid_argument("curve library entry " + std::to_string(i) + ": entries out of order");
            if (!std::isfinite(e.a) || !std::isfinite(e.b) || !std::isfinite(e.c) || !std::isfinite(e.sf) ||
                !(e.sf > 0.0) || !std::isfinite(e.dx) || !std::isfinite(e.dy) || !std::isfinite(e.dtheta))
                throw std::invalid_argument("curve library entry " + std::to_string(i) + ": non-finite curve");
            fillGridFields(e);
        }
        buildIndex();
    }

    CurveLibrary CurveLibrary::generate(const VehicleParams &vehicle)
    {
        return generate(vehicle, CurveLibraryConfig::defaultsFor(vehicle));
    }

    CurveLibrary CurveLibrary::generate(const VehicleParams &vehicle, const CurveLibraryConfig &config)
    {
        CurveLibrary lib(vehicle, config);
        CurveSolverOptions options;
        options.maxCurvature = vehicle.maxCurvature;
        options.maxCurvatureRate = vehicle.maxCurvatureRate;
        const CurveSolver solver(options);
        const int nk = config.curvatureLevelCount;
        for (int k0 = 0; k0 < nk; ++k0)
            for (int ri = 0; ri < config.radiusCount; ++ri)
                for (int bi = 0; bi < config.azimuthCount; ++bi)
                    for (int hi = 0; hi < config.headingCount; ++hi)
                        for (int kf = 0; kf < nk; ++kf)
                        {
                            CurveEntry e;
                            e.startLevel = static_cast<std::uint8_t>(k0);
                            e.endLevel = static_cast<std::uint8_t>(kf);
                            e.radiusIndex = static_cast<std::uint8_t>(ri);
                            e.azimuthIndex = static_cast<std::uint8_t>(bi);
                            e.headingIndex = static_cast<std::uint8_t>(hi);
                            lib.fillGridFields(e);
                            const double dtheta =
                                naturalHeading(e.kappa0, e.kappaF, e.r, e.beta) + lib.headingOffset(ri, hi);
                            const auto res = solver.solve(e.kappa0, e.kappaF, e.r * std::cos(e.beta),
                                                          e.r * std::sin(e.beta), dtheta);
                            if (!res.feasible() || !(res.curve.length() < config.maxLength))
                                continue;
                            const CubicCurvatureCurve &curve = res.curve;
                            e.a = curve.a();
                            e.b = curve.b();
                            e.c = curve.c();
                            e.sf = curve.length();
                            const Pose2 end = curve.endPose();
                            e.dx = end.x;
                            e.dy = end.y;
                            e.dtheta = end.theta;
                            lib.entries_.push_back(e);
                        }
        lib.buildIndex();
        return lib;
    }

    double CurveLibrary::curvatureLevel(int i) const
    {
        return symmetricPoint(vehicle_.maxCurvature, i, config_.curvatureLevelCount);
    }

    int CurveLibrary::nearestCurvatureLevel(double kappa) const
    {
        if (std::isnan(kappa))
            return config_.curvatureLevelCount / 2;
        return nearestIndex(kappa, -vehicle_.maxCurvature, vehicle_.maxCurvature, config_.curvatureLevelCount);
    }

    int CurveLibrary::exactCurvatureLevel(double kappa) const
    {
        const int i = nearestCurvatureLevel(kappa);
        return std::abs(curvatureLevel(i) - kappa) <= 1e-9 ? i : -1;
    }

    double CurveLibrary::radius(int i) const
    {
        return gridPoint(config_.minRadius, config_.maxRadius, i, config_.radiusCount);
    }

    void CurveLibrary::azimuthRange(int level, int radiusIndex, double &lo, double &hi) const
    {
        const double kmax = vehicle_.maxCurvature, r = radius(radiusIndex), k0 = curvatureLevel(level);
        const double dk = std::min(2.0 * kmax, config_.curvatureChangeMargin * vehicle_.maxCurvatureRate * r);
        const double kLo = std::max(-kmax, k0 - dk), kHi = std::min(kmax, k0 + dk);
        constexpr double HALF_PI = 1.57079632679489661923;
        lo = std::clamp(r * (k0 / 3.0 + kLo / 6.0), -HALF_PI, HALF_PI);
        hi = std::clamp(r * (k0 / 3.0 + kHi / 6.0), -HALF_PI, HALF_PI);
    }

    double CurveLibrary::azimuth(int level, int radiusIndex, int j) const
    {
        double lo, hi;
        azimuthRange(level, radiusIndex, lo, hi);
        return gridPoint(lo, hi, j, config_.azimuthCount);
    }

    double CurveLibrary::headingOffset(int radiusIndex, int k) const
    {
        return symmetricPoint(config_.headingSpread * radius(radiusIndex) / config_.maxRadius, k, config_.headingCount);
    }

    double CurveLibrary::naturalHeading(double kappa0, double kappaF, double r, double beta)
    {
        // Knots with c = 0 (p0 - 3 p1 + 3 p2 - p3 = 0) and r (13 p0 + 36 p1 + 9 p2 + 2 p3)/120 = beta.
        const double rhs = 120.0 * beta / r - 13.0 * kappa0 - 2.0 * kappaF;
        const double p1 = (rhs - 3.0 * (kappaF - kappa0)) / 45.0;
        const double p2 = p1 + (kappaF - kappa0) / 3.0;
        return r * (kappa0 + 3.0 * p1 + 3.0 * p2 + kappaF) / 8.0;
    }

    void CurveLibrary::fillGridFields(CurveEntry &e) const
    {
        e.r = radius(e.radiusIndex);
        e.beta = azimuth(e.startLevel, e.radiusIndex, e.azimuthIndex);
        e.kappa0 = curvatureLevel(e.startLevel);
        e.kappaF = curvatureLevel(e.endLevel);
    }

    std::size_t CurveLibrary::cellIndex(int level, int radiusIndex, int azimuthIndex) const
    {
        return (static_cast<std::size_t>(level) * config_.radiusCount + radiusIndex) * config_.azimuthCount +
               azimuthIndex;
    }

    CurveEntryRange CurveLibrary::levelEntries(int level) const
    {
        const auto first = std::lower_bound(entries_.begin(), entries_.end(), level,
                                            [](const CurveEntry &e, int l) { return e.startLevel < l; });
        const auto last =
            std::upper_bound(first, entries_.end(), level, [](int l, const CurveEntry &e) { return l < e.startLevel; });
        return CurveEntryRange{static_cast<std::size_t>(first - entries_.begin()),
                               static_cast<std::size_t>(last - entries_.begin())};
    }

    void CurveLibrary::buildIndex()
    {
        const int nk = config_.curvatureLevelCount, nr = config_.radiusCount, nb = config_.azimuthCount;
        cells_.assign(static_cast<std::size_t>(nk) * nr * nb, CurveEntryRange{});
        for (std::size_t i = 0; i < entries_.size();)
        {
            const CurveEntry &e = entries_[i];
            const std::size_t c = cellIndex(e.startLevel, e.radiusIndex, e.azimuthIndex);
            std::size_t j = i;
            while (j < entries_.size() &&
                   cellIndex(entries_[j].startLevel, entries_[j].radiusIndex, entries_[j].azimuthIndex) == c)
                ++j;
            cells_[c] = CurveEntryRange{i, j};
            i = j;
        }
        redirectEmptyCells();
    }

    namespace
    {
        /** Where an empty cell is redirected: its distance key (rings, azimuths, azimuths from straight
            ahead; compared lexicographically) and the cell. */
        struct Redirection
        {
            std::tuple<int, int, int> key;
            std::size_t cell{0};
        };

        /** The non-empty azimuth of \e filled (sorted) nearest to \e b, ties towards \e straight, then
            the lower index; -1 when \e filled is empty. */
        int nearestFilledAzimuth(const std::vector<int> &filled, int b, int straight)
        {
            const auto up = std::lower_bound(filled.begin(), filled.end(), b);
            int best = -1;
            const auto consider = [&](int b2)
            {
                if (best < 0 || std::make_pair(std::abs(b2 - b), std::abs(b2 - straight)) <
                                    std::make_pair(std::abs(best - b), std::abs(best - straight)))
                    best = b2;
            };
            if (up != filled.begin())
                consider(*(up - 1));
            if (up != filled.end())
                consider(*up);
            return best;
        }
    } // namespace

    // An empty cell is redirected to the non-empty cell of its level that is nearest in rings, then in
    // azimuths, then nearest to the straight-ahead azimuth of its own ring; ties towards lower indices.
    // Per empty cell this looks at the one or two nearest non-empty rings and, in each, the two nearest
    // non-empty azimuths, so building the index is linear in the grid's cells (times a logarithm).
    void CurveLibrary::redirectEmptyCells()
    {
        const int nk = config_.curvatureLevelCount, nr = config_.radiusCount, nb = config_.azimuthCount;
        redirect_.resize(cells_.size());
        std::vector<std::vector<int>> filled(static_cast<std::size_t>(nr)); // per ring: its non-empty azimuths
        std::vector<int> filledRings;
        for (int k = 0; k < nk; ++k)
        {
            filledRings.clear();
            for (int r = 0; r < nr; ++r)
            {
                filled[r].clear();
                for (int b = 0; b < nb; ++b)
                    if (!cells_[cellIndex(k, r, b)].empty())
                        filled[r].push_back(b);
                if (!filled[r].empty())
                    filledRings.push_back(r);
            }
            for (int r = 0; r < nr; ++r)
            {
                double lo, hi;
                azimuthRange(k, r, lo, hi);
                const int straight = nearestIndex(0.0, lo, hi, nb);
                const auto up = std::lower_bound(filledRings.begin(), filledRings.end(), r);
                std::vector<int> nearestRings;
                if (up != filledRings.begin())
                    nearestRings.push_back(*(up - 1));
                if (up != filledRings.end() &&
                    (nearestRings.empty() || std::abs(*up - r) <= std::abs(nearestRings.front() - r)))
                {
                    if (!nearestRings.empty() && std::abs(*up - r) < std::abs(nearestRings.front() - r))
                        nearestRings.clear();
                    nearestRings.push_back(*up);
                }
                for (int b = 0; b < nb; ++b)
                {
                    const std::size_t self = cellIndex(k, r, b);
                    redirect_[self] = static_cast<std::uint32_t>(self);
                    if (!cells_[self].empty())
                        continue;
                    bool found = false;
                    Redirection best;
                    for (int r2 : nearestRings)
                    {
                        const int b2 = nearestFilledAzimuth(filled[r2], b, straight);
                        const auto key = std::make_tuple(std::abs(r2 - r), std::abs(b2 - b), std::abs(b2 - straight));
                        if (!found || key < best.key)
                        {
                            best = Redirection{key, cellIndex(k, r2, b2)};
                            found = true;
                        }
                    }
                    if (found)
                        redirect_[self] = static_cast<std::uint32_t>(best.cell);
                }
            }
        }
    }

    CurveEntryRange CurveLibrary::cell(int level, int radiusIndex, int azimuthIndex) const
    {
        if (level < 0 || level >= config_.curvatureLevelCount || radiusIndex < 0 ||
            radiusIndex >= config_.radiusCount || azimuthIndex < 0 || azimuthIndex >= config_.azimuthCount)
            throw std::out_of_range("CurveLibrary::cell: index out of the grid");
        return cells_[cellIndex(level, radiusIndex, azimuthIndex)];
    }

    CurveEntryRange CurveLibrary::lookup(int level, double r, double beta) const
    {
        if (level < 0 || level >= config_.curvatureLevelCount)
            throw std::out_of_range("CurveLibrary::lookup: curvature level " + std::to_string(level) + " out of [0, " +
                                    std::to_string(config_.curvatureLevelCount) + ")");
        const int ri = nearestIndex(r, config_.minRadius, config_.maxRadius, config_.radiusCount);
        double lo, hi;
        azimuthRange(level, ri, lo, hi);
        const int bi = nearestIndex(beta, lo, hi, config_.azimuthCount);
        return cells_[redirect_[cellIndex(level, ri, bi)]];
    }
} // namespace lastmile
