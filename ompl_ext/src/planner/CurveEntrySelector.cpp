#include "lastmile/ompl_ext/planner/CurveEntrySelector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "PlanarNorm.h"
#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/planner/BestByScore.h"

namespace lastmile
{
    namespace
    {
        /** Weight of the tie-break towards ending straighter (such nodes extend in more directions). */
        constexpr double STRAIGHTER_END_WEIGHT = 1e-3;
        /** Weight (rad per kmax) of a turning step's end curvature against the heading it misses. */
        constexpr double TURN_END_CURVATURE_WEIGHT = 1.0;
        /** Weight of the bearing of the target from a two-step curve's end in that curve's score. */
        constexpr double TWO_STEP_BEARING_WEIGHT = 0.5;
        /** Below this distance (m) a steering step's end is at the target: only the heading change counts. */
        constexpr double STEER_AT_TARGET = 1e-6;
        constexpr double REJECTED = std::numeric_limits<double>::infinity();
        /** Relative and absolute rounding allowances of a lower bound on a score computed another way. */
        constexpr double BOUND_SLACK = 1.0 - 1e-12;
        constexpr double BOUND_ABS_SLACK = 1e-9;
        /** Below this end distance (m) the steering score's bound is the distance alone (1 / d rounding). */
        constexpr double BOUND_MIN_DISTANCE = 0.01;
    } // namespace

    CurveEntrySelector::CurveEntrySelector(std::shared_ptr<const CurveLibrary> library)
        : library_(std::move(library)), turnRadius_(1.0 / library_->vehicle().maxCurvature),
          maxCurvature_(library_->vehicle().maxCurvature), entryEndCos_(library_->size()),
          entryEndSin_(library_->size())
    {
        for (std::size_t i = 0; i < library_->size(); ++i)
        {
            entryEndCos_[i] = std::cos(library_->entry(i).dtheta);
            entryEndSin_[i] = std::sin(library_->entry(i).dtheta);
        }
    }

    bool CurveEntrySelector::isUsed(const UsedEntries &used, std::size_t entry)
    {
        const std::size_t word = entry / 64;
        return word < used.size() && ((used[word] >> (entry % 64)) & 1U) != 0;
    }

    void CurveEntrySelector::markUsed(UsedEntries &used, std::size_t entry) const
    {
        if (used.empty())
            used.assign((library_->size() + 63) / 64, 0);
        used[entry / 64] |= std::uint64_t{1} << (entry % 64);
    }

    std::size_t CurveEntrySelector::bestCellEntry(const UsedEntries &used, const CurveEntryRange &cell,
                                                  const Pose2 &rel) const
    {
        const auto score = [&](std::size_t i)
        {
            if (isUsed(used, i))
                return REJECTED;
            const CurveEntry &e = library_->entry(i);
            const double dir = std::atan2(rel.y - e.dy, rel.x - e.dx);
            return std::abs(normalizeAngle(dir - e.dtheta)) +
                   STRAIGHTER_END_WEIGHT * std::abs(e.kappaF) / maxCurvature_;
        };
        return bestEntryByScore(cell, nothingChosen(none()), score).item;
    }

    std::size_t CurveEntrySelector::nearestLevelEntry(const UsedEntries &used, int level,
                                                      const Eigen::Vector2d &aim) const
    {
        const auto distance = [&](std::size_t i)
        {
            const CurveEntry &e = library_->entry(i);
            return isUsed(used, i) ? REJECTED : planarNorm(e.dx - aim.x(), e.dy - aim.y());
        };
        return bestEntryByScore(library_->levelEntries(level), nothingChosen(none()), distance).item;
    }

    std::size_t CurveEntrySelector::turnEntry(const UsedEntries &used, int level, double turn) const
    {
        // A turning step may be followed by a cusp, which keeps the curvature: a curved end would first turn
        // the car back after it, so straighter ends are preferred.
        const auto miss = [&](std::size_t i)
        {
            if (isUsed(used, i))
                return REJECTED;
            const CurveEntry &e = library_->entry(i);
            return std::abs(angleDifference(turn, e.dtheta)) +
                   TURN_END_CURVATURE_WEIGHT * std::abs(e.kappaF) / maxCurvature_;
        };
        return bestEntryByScore(library_->levelEntries(level), nothingChosen(none()), miss).item;
    }

    std::size_t CurveEntrySelector::twoStepEntry(const UsedEntries &used, int level, const PathNode &target,
                                                 const Pose2 &relTarget, double distance, double bearing,
                                                 double maxEndDistance) const
    {
        const CurveLibrary &lib = *library_;
        const auto score = [&](std::size_t i)
        {
            if (isUsed(used, i))
                return REJECTED;
            const CurveEntry &e = lib.entry(i);
            const Pose2 rel = relativeToEntryEnd(i, relTarget);
            const double dE = planarNorm(rel.x, rel.y);
            if (dE < lib.config().minRadius || dE > maxEndDistance)
                return REJECTED;
            const double bE = std::atan2(rel.y, rel.x);
            // How far the heading change differs from the natural one of a curve through both.
            return std::abs(CurveLibrary::naturalHeading(e.kappaF, target.kappa, dE, bE) - normalizeAngle(rel.theta)) +
                   TWO_STEP_BEARING_WEIGHT * std::abs(bE);
        };
        ScoredItem<std::size_t> best{none(), TWO_STEP_MAX_SCORE};
        for (int ri = 0; ri < lib.config().radiusCount && lib.radius(ri) < distance; ++ri)
            best = bestEntryByScore(lib.lookup(level, lib.radius(ri), bearing), best, score);
        return best.item;
    }

    std::size_t CurveEntrySelector::steerEntry(const UsedEntries &used, const PathNode &from, const PathNode &to) const
    {
        // Pose distance in from's frame: near, ahead, and with the heading change a curve through both
        // would naturally have.
        const Pose2 relTo = relativePose(from.pose, to.pose);
        const auto score = [&](std::size_t i, const Pose2 &rel, double d)
        {
            const CurveEntry &e = library_->entry(i);
            const double b = std::atan2(rel.y, rel.x);
            const double turn =
                d > STEER_AT_TARGET
                    ? std::abs(CurveLibrary::naturalHeading(e.kappaF, to.kappa, d, b) - normalizeAngle(rel.theta))
                    : std::abs(normalizeAngle(rel.theta));
            return d + turnRadius_ * (std::abs(b) + turn);
        };
        // The score is d + R f(b), f(b) = |b| + turn, b the bearing. The natural heading is 2 b + c with
        // c = d (kappa_to - kappaF) / 6, so turn = 2 |b - a|, a = (theta - c) / 2. b has the sign of y and
        // |b| >= bL: |y| / d ahead (|b| >= sin |b|), pi - (pi / 2) |y| / d behind (Jordan's inequality). Over
        // such b, f is smallest at b = a (f = |a|) when a lies on b's side beyond bL, else at bL. That bound
        // needs no atan2: the entry with the smallest bound is scored first, and then only the entries whose
        // bound (less a hair of slack for rounding) does not exceed the best score.
        const auto lowerBound = [&](std::size_t i, const Pose2 &rel, double d)
        {
            if (!(d >= BOUND_MIN_DISTANCE)) // the score is d plus a non-negative term
                return d;
            const double a = 0.5 * (rel.theta - d * (to.kappa - library_->entry(i).kappaF) / 6.0);
            const double sine = std::abs(rel.y) / d;
            const double bL = rel.x >= 0.0 ? sine : M_PI - 0.5 * M_PI * sine;
            const double u = rel.y > 0.0 ? a : -a; // a on b's side
            const double f = rel.y == 0.0 ? std::max(std::abs(a), bL) : (u >= bL ? u : 3.0 * bL - 2.0 * u);
            return (d + turnRadius_ * f) * BOUND_SLACK - BOUND_ABS_SLACK;
        };
        const CurveEntryRange all = library_->levelEntries(library_->nearestCurvatureLevel(from.kappa));
        thread_local std::vector<double> bounds;
        bounds.assign(all.size(), REJECTED);
        std::size_t first = none();
        for (std::size_t i = all.begin; i < all.end; ++i)
        {
            if (isUsed(used, i))
                continue;
            const Pose2 rel = relativeToEntryEnd(i, relTo);
            bounds[i - all.begin] = lowerBound(i, rel, planarNorm(rel.x, rel.y));
            if (first == none() || bounds[i - all.begin] < bounds[first - all.begin])
                first = i;
        }
        ScoredItem<std::size_t> best = nothingChosen(none());
        // The smallest score, ties to the smaller index (bestEntryByScore()'s choice in any visiting order).
        const auto consider = [&](std::size_t i)
        {
            const Pose2 rel = relativeToEntryEnd(i, relTo);
            const double s = score(i, rel, planarNorm(rel.x, rel.y));
            if (s < best.score || (s == best.score && best.item != none() && i < best.item))
                best = {i, s};
        };
        if (first == none())
            return none();
        consider(first);
        for (std::size_t i = all.begin; i < all.end; ++i)
            if (i != first && !isUsed(used, i) && !(bounds[i - all.begin] > best.score))
                consider(i);
        return best.item;
    }

    Pose2 CurveEntrySelector::relativeToEntryEnd(std::size_t entry, const Pose2 &target) const
    {
        const CurveEntry &e = library_->entry(entry);
        const double c = entryEndCos_[entry], s = entryEndSin_[entry];
        const double dx = target.x - e.dx, dy = target.y - e.dy;
        return {c * dx + s * dy, -s * dx + c * dy, angleDifference(target.theta, e.dtheta)};
    }
} // namespace lastmile
