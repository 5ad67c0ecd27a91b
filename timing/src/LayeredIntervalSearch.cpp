#include "lastmile/timing/LayeredIntervalSearch.h"

#include <algorithm>
#include <cmath>

#include "lastmile/timing/SegmentMotion.h"

namespace lastmile::timing
{
    namespace
    {
        struct Label
        {
            double t;
            double v;
            int parent; ///< index of the parent label (in the previous layer)
        };

        /** An end speed of a segment and the durations that reach it from a label's speed. */
        struct Target
        {
            double v1;
            std::size_t level; ///< v1's speed bucket, computed once per target (not per arrival)
            TimeInterval durations[MAX_DURATION_INTERVALS];
            int durationCount;
        };

        /** The targets [first, end) of the labels of one layer that have speed v0. */
        struct Expansion
        {
            double v0;
            std::size_t first, end;
        };

        /**
         * std::lround(x) for 0 <= x < 2^52 (the search's speed levels), without the library call: the
         * truncation is the floor there and x - floor(x) is exact, so ties round up as lround's do.
         */
        inline std::size_t roundLevel(double x)
        {
            const auto r = static_cast<std::size_t>(x);
            return r + (x - static_cast<double>(r) >= 0.5 ? 1 : 0);
        }
    } // namespace

    LayeredIntervalSearch::LayeredIntervalSearch(const IntervalSearchOptions &options) : options_(options)
    {
        options_.speedLevels = std::max(2, options_.speedLevels);
    }

    IntervalSearchResult LayeredIntervalSearch::search(const TimingProblemData &data,
                                                       const std::vector<int> *sequence) const
    {
        IntervalSearchResult result;
        const std::size_t n = data.nodeCount();
        const MotionLimits limits = data.limits.shrunk(options_.limitMargin);
        // Targets are taken a hair inside the reachable range so the constant-acceleration extreme
        // keeps a non-empty duration set after rounding.
        const int L = options_.speedLevels;
        // Every segment has its own speed limit (its direction's, or lower), shrunk the same way.
        auto limitsOf = [&](std::size_t i) {
            return MotionLimits{data.maxSpeed(i), data.limits.maxAccel}.shrunk(options_.limitMargin);
        };

        // Remaining length to the next rest node (a cusp or the goal) at every node: the car must still be
        // able to stop there.
        std::vector<double> remaining(n, 0.0);
        for (std::size_t i = n - 1; i-- > 0;)
            remaining[i] = (data.atRest(i + 1) ? 0.0 : remaining[i + 1]) + data.segmentLengths[i];

        // The start speed is given, not chosen: it may lie above the margin-shrunk limit (a car cruising at
        // max speed). The first segment then allows speeds up to it; every later one keeps the shrunk limit.
        MotionLimits startLimits = limitsOf(0);
        startLimits.maxSpeed = std::max(startLimits.maxSpeed, data.startSpeed);
        // All layers in one array (layer i is [layerBegin[i], layerBegin[i + 1])): one allocation instead of
        // one growing vector per layer; parents are indices into the whole array.
        std::vector<Label> labels;
        labels.reserve(16 * n);
        std::vector<std::size_t> layerBegin(n + 1, 0);
        if (data.startSpeed > data.maxSpeed(0) ||
            data.startSpeed * data.startSpeed > 2.0 * limits.maxAccel * remaining[0])
        {
            result.blockingNode = static_cast<int>(n - 1);
            return result;
        }
        if (findInterval(data.segmentSafe[0], data.startTime) >= 0)
            labels.push_back({data.startTime, data.startSpeed, -1});
        // A car at rest may stand at the start pose and leave when a later safe interval of segment 0
        // opens (one that lets it pass where the earlier ones are blocked or too short).
        if (options_.waitAtStart && data.startSpeed == 0.0)
        {
            const double latest = data.latestDeparture();
            int offered = 0;
            for (const TimeInterval &K : data.segmentSafe[0])
            {
                if (K.begin <= data.startTime)
                    continue;
                if (K.begin > latest || offered == MAX_START_DEPARTURES)
                    break;
                labels.push_back({K.begin, 0.0, -1});
                ++offered;
            }
        }
        layerBegin[1] = labels.size();
        if (labels.empty())
        {
            result.blockingNode = 0;
            return result;
        }

        std::vector<Target> targets;       // of every distinct label speed in the layer, reused across layers
        std::vector<Expansion> expansions; // per distinct label speed: its range of targets
        std::vector<int> bucket;           // reused across layers
        targets.reserve(128);
        expansions.reserve(32);
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            const bool last = i + 2 == n;
            const bool rest = data.atRest(i + 1); // the last node or a cusp: arrival at rest
            const MotionLimits segmentLimits = limitsOf(i);
            const MotionLimits reachLimits = segmentLimits.shrunk(1e-6);
            const double vmax = segmentLimits.maxSpeed;
            const double wait = data.dwell(i); // standstill at node i (a cusp) before the segment is driven
            const IntervalList &here = data.segmentSafe[i];
            const IntervalList *next = last ? nullptr : &data.segmentSafe[i + 1];
            // Buckets of layer i + 1: (interval of segment i + 1) x speed level; the last layer has one.
            const std::size_t intervalsNext = last ? 1 : next->size();
            bucket.assign(intervalsNext * static_cast<std::size_t>(L), -1);
            const std::size_t outBegin = labels.size();
            const double ds = data.segmentLengths[i];
            // The car must still be able to stop at the next rest node, and must not enter the next
            // segment faster than that segment's limit.
            const double stopCap = std::min(std::sqrt(2.0 * reachLimits.maxAccel * remaining[i + 1]),
                                            last ? HUGE_VAL : limitsOf(i + 1).shrunk(1e-6).maxSpeed);

            auto offer = [&](double t1, double v1, std::size_t level, int parent)
            {
                std::size_t key = 0;
                if (!last)
                {
                    const int k = findInterval(*next, t1);
                    if (k < 0 || (sequence && k != (*sequence)[i + 1]))
                        return;
                    key = static_cast<std::size_t>(k) * static_cast<std::size_t>(L);
                }
                key += level;
                int &slot = bucket[key];
                if (slot < 0)
                {
                    slot = static_cast<int>(labels.size());
                    labels.push_back({t1, v1, parent});
                }
                else if (t1 < labels[static_cast<std::size_t>(slot)].t)
                    labels[static_cast<std::size_t>(slot)] = {t1, v1, parent};
            };

            // Every label of this layer with the same speed has the same end-speed targets and durations:
            // they are computed once per distinct speed (labels in different buckets often share one).
            expansions.clear();
            targets.clear();
            auto expansionFor = [&](double v0) -> const Expansion &
            {
                for (const Expansion &e : expansions)
                    if (e.v0 == v0)
                        return e;
                Expansion e{v0, targets.size(), targets.size()};
                TimeInterval reach = reachableEndSpeeds(ds, v0, reachLimits);
                reach.end = std::min(reach.end, stopCap);
                // The current speed and the reachable extremes are often grid levels too: each target is
                // expanded once (a repeated one would offer the same arrivals again).
                auto target = [&](double u)
                {
                    for (std::size_t k = e.first; k < targets.size(); ++k)
                        if (targets[k].v1 == u)
                            return;
                    // Filled in place (no copy of the durations just written).
                    Target &tg = targets.emplace_back();
                    tg.v1 = u;
                    tg.level = roundLevel(u / vmax * (L - 1)); // u >= 0
                    tg.durationCount = feasibleDurations(ds, v0, u, i == 0 ? startLimits : segmentLimits, tg.durations);
                };
                if (!reach.empty())
                {
                    if (rest)
                    {
                        if (reach.begin <= 0.0)
                            target(0.0);
                    }
                    else
                    {
                        target(reach.begin);
                        target(reach.end);
                        if (reach.contains(v0))
                            target(v0);
                        for (int k = 0; k < L; ++k)
                        {
                            const double u = vmax * k / (L - 1);
                            if (reach.contains(u))
                                target(u);
                        }
                    }
                }
                e.end = targets.size();
                expansions.push_back(e);
                return expansions.back();
            };

            for (std::size_t li = layerBegin[i]; li < layerBegin[i + 1]; ++li)
            {
                const Label lab = labels[li]; // a copy: offer() appends to labels
                const int j = findInterval(here, lab.t);
                if (j < 0 || (sequence && j != (*sequence)[i]))
                    continue;
                const TimeInterval J = here[static_cast<std::size_t>(j)];
                const double jEnd = std::min(J.end, data.horizonEnd);
                const Expansion &e = expansionFor(lab.v);
                for (std::size_t k = e.first; k < e.end; ++k)
                {
                    const Target &tg = targets[k];
                    if (tg.durationCount == 0)
                        continue;
                    const double v1 = tg.v1;
                    const double tFast = lab.t + wait + tg.durations[0].begin;
                    if (tFast <= jEnd)
                        offer(tFast, v1, tg.level, static_cast<int>(li));
                    if (last)
                        continue;
                    // Arrive exactly when a later safe interval of the next segment opens.
                    for (const TimeInterval &K : *next)
                    {
                        if (K.begin <= tFast || K.begin > jEnd)
                            continue;
                        const double dt = K.begin - lab.t - wait;
                        if (std::any_of(tg.durations, tg.durations + tg.durationCount,
                                        [dt](const TimeInterval &d) { return d.contains(dt); }))
                            offer(K.begin, v1, tg.level, static_cast<int>(li));
                    }
                }
            }
            layerBegin[i + 2] = labels.size();
            if (labels.size() == outBegin)
            {
                result.blockingNode = static_cast<int>(i + 1);
                return result;
            }
        }

        // Earliest arrival at rest at the last node, then backtrack.
        std::size_t best = layerBegin[n - 1];
        for (std::size_t k = best + 1; k < layerBegin[n]; ++k)
            if (labels[k].t < labels[best].t)
                best = k;
        result.found = true;
        result.t.assign(n, 0.0);
        result.v.assign(n, 0.0);
        int idx = static_cast<int>(best);
        for (std::size_t i = n; i-- > 0;)
        {
            const Label &lab = labels[static_cast<std::size_t>(idx)];
            result.t[i] = lab.t;
            result.v[i] = lab.v;
            idx = lab.parent;
        }
        result.v[n - 1] = 0.0;
        result.sequence.resize(n - 1);
        for (std::size_t i = 0; i + 1 < n; ++i)
            result.sequence[i] = findInterval(data.segmentSafe[i], result.t[i]);
        return result;
    }
} // namespace lastmile::timing
