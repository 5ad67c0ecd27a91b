#include "lastmile/ompl_ext/planner/CurvePathShortcutter.h"

#include <cmath>

#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        constexpr double DEFAULT_SHORTCUT_CAR_LENGTHS = 15.0; // 60 m for the default car
        /** A replacement must save more than this (m): rounding-level gains would only churn the path. */
        constexpr double MIN_SAVING = 1e-6;

        /** Vertex \e k of a path: segment k's start, or the path's end for k = segments.size(). */
        PathNode vertexOf(const std::vector<CurveSegment> &segments, std::size_t k)
        {
            return k < segments.size() ? segments[k].start : segments.back().end();
        }
    } // namespace

    CurvePathShortcutter::CurvePathShortcutter(const ob::SpaceInformationPtr &si)
        : space_(requireCurvatureSpace(si, "CurvePathShortcutter")), validation_(si)
    {
        maxShortcutLength_ = DEFAULT_SHORTCUT_CAR_LENGTHS * space_->vehicle().length;
        maxPieceLength_ = MAX_EDGE_CAR_FRACTION * space_->vehicle().length; // as CurveBiRRT's edges
    }

    void CurvePathShortcutter::setMaxShortcutLength(double length)
    {
        if (!std::isfinite(length) || !(length > 0.0))
            throw ompl::Exception("CurvePathShortcutter", "max shortcut length must be a positive finite number");
        maxShortcutLength_ = length;
    }

    void CurvePathShortcutter::setMaxPieceLength(double length)
    {
        if (!std::isfinite(length) || !(length > 0.0))
            throw ompl::Exception("CurvePathShortcutter", "max piece length must be a positive finite number");
        maxPieceLength_ = length;
    }

    std::vector<CurveSegment> CurvePathShortcutter::shortcut(const std::vector<CurveSegment> &segments,
                                                             const ob::PlannerTerminationCondition &ptc) const
    {
        std::vector<CurveSegment> path = segments;
        for (unsigned int pass = 0; pass < passes_ && !ptc(); ++pass)
            if (!shortcutOnce(path, ptc))
                break;
        return path;
    }

    bool CurvePathShortcutter::greedyPass(std::vector<CurveSegment> &segments,
                                          const ob::PlannerTerminationCondition &ptc, const Replacer &replace) const
    {
        const std::size_t n = segments.size();
        if (n < 2)
            return false;
        // along[k]: the arc length to vertex k (segment k's start, or the path's end for k = n).
        std::vector<double> along(n + 1, 0.0);
        for (std::size_t k = 0; k < n; ++k)
            along[k + 1] = along[k] + segments[k].curve.length();
        std::vector<CurveSegment> out;
        std::vector<CurveSegment> pieces;
        bool changed = false;
        std::size_t i = 0;
        while (i < n)
        {
            std::size_t reach = i + 1;
            while (reach < n && along[reach + 1] - along[i] <= maxShortcutLength_)
                ++reach;
            std::size_t joined = i + 1;
            for (std::size_t j = reach; j >= i + 2 && !ptc(); --j)
                if (replace(i, j, along[j] - along[i], pieces))
                {
                    joined = j;
                    break;
                }
            if (joined == i + 1)
                out.push_back(segments[i]);
            else
            {
                out.insert(out.end(), pieces.begin(), pieces.end());
                changed = true;
            }
            i = joined;
        }
        // Arc lengths counted on from the path's start, as CurveBiRRT's segments are.
        double s = segments.front().start.s;
        for (CurveSegment &seg : out)
        {
            seg.start.s = s;
            s += seg.curve.length();
        }
        segments = std::move(out);
        return changed;
    }

    bool CurvePathShortcutter::shortcutOnce(std::vector<CurveSegment> &segments,
                                            const ob::PlannerTerminationCondition &ptc) const
    {
        return greedyPass(segments, ptc,
                          [&](std::size_t i, std::size_t j, double stretch, std::vector<CurveSegment> &pieces)
                          { return replacement(vertexOf(segments, i), vertexOf(segments, j), stretch, pieces); });
    }

    void CurvePathShortcutter::setReversingCosts(const ReversingCosts &costs)
    {
        ReversingLengthObjective::requireValid(costs);
        costs_ = costs;
    }

    std::vector<CurveSegment>
    CurvePathShortcutter::shortcutAcrossCusps(const std::vector<CurveSegment> &segments,
                                              const ob::PlannerTerminationCondition &ptc) const
    {
        std::vector<CurveSegment> path = segments;
        for (unsigned int pass = 0; pass < passes_ && hasCusp(path) && !ptc(); ++pass)
            if (!shortcutCuspsOnce(path, ptc))
                break;
        return path;
    }

    bool CurvePathShortcutter::shortcutCuspsOnce(std::vector<CurveSegment> &segments,
                                                 const ob::PlannerTerminationCondition &ptc) const
    {
        const std::size_t n = segments.size();
        // Prefix sums over the edges: cost of driving (weighted when reversed), and cusps, where cusps[k]
        // counts the direction changes at the vertices 1..k-1 (vertex k: where edge k starts).
        std::vector<double> driving(n + 1, 0.0);
        std::vector<int> cusps(n + 1, 0);
        for (std::size_t k = 0; k < n; ++k)
        {
            driving[k + 1] =
                driving[k] + segments[k].curve.length() * (segments[k].start.reverse ? costs_.reverseWeight : 1.0);
            cusps[k + 1] = cusps[k] + (k > 0 && segments[k].start.reverse != segments[k - 1].start.reverse);
        }
        const auto cuspsWithin = [&](std::size_t i, std::size_t j) { return cusps[j] - cusps[i + 1]; }; // (i, j)
        const auto cuspAt = [&](std::size_t k) // at vertex k, 0 < k < n
        { return k > 0 && k < n && segments[k].start.reverse != segments[k - 1].start.reverse ? 1 : 0; };

        return greedyPass(segments, ptc,
                          [&](std::size_t i, std::size_t j, double, std::vector<CurveSegment> &pieces)
                          {
                              if (cuspsWithin(i, j) == 0)
                                  return false; // a run of one direction: shortcut()'s
                              const double replaced = driving[j] - driving[i] +
                                                      costs_.cuspPenalty * (cuspsWithin(i, j) + cuspAt(i) + cuspAt(j));
                              const std::optional<bool> before =
                                  i > 0 ? std::optional<bool>(segments[i - 1].start.reverse) : std::nullopt;
                              const std::optional<bool> after =
                                  j < n ? std::optional<bool>(segments[j].start.reverse) : std::nullopt;
                              return crossingReplacement(vertexOf(segments, i), vertexOf(segments, j), before, after,
                                                         replaced - MIN_SAVING, pieces);
                          });
    }

    bool CurvePathShortcutter::crossingReplacement(const PathNode &from, const PathNode &to,
                                                   const std::optional<bool> &before, const std::optional<bool> &after,
                                                   double budget, std::vector<CurveSegment> &pieces) const
    {
        double best = budget;
        bool found = false;
        for (const bool reverse : {false, true})
        {
            if (reverse && !space_->reversing())
                break;
            const CurveSolverResult res = reverse ? space_->connectBackwards(from, to) : space_->connect(from, to);
            if (!res.feasible())
                continue;
            const int made = (before && *before != reverse) + (after && *after != reverse);
            const double cost = res.curve.length() * (reverse ? costs_.reverseWeight : 1.0) + costs_.cuspPenalty * made;
            PathNode start = from;
            start.reverse = reverse;
            if (!(cost < best) || !validation_.curveValid(start, res.curve))
                continue;
            std::vector<CurveSegment> candidate = splitCurve(start, res.curve, maxPieceLength_);
            if (!validation_.piecesValid(candidate, to))
                continue;
            best = cost;
            pieces = std::move(candidate);
            found = true;
        }
        return found;
    }

    bool CurvePathShortcutter::replacement(const PathNode &from, const PathNode &to, double stretch,
                                           std::vector<CurveSegment> &pieces) const
    {
        const CurveSolverResult res = space_->connect(from, to);
        if (!res.feasible() || !(res.curve.length() < stretch - MIN_SAVING))
            return false;
        if (!validation_.curveValid(from, res.curve))
            return false;
        pieces = splitCurve(from, res.curve, maxPieceLength_);
        return validation_.piecesValid(pieces, to);
    }
} // namespace lastmile
