#include "lastmile/timing/TimeInterval.h"

#include <algorithm>

namespace lastmile::timing
{
    IntervalList mergeIntervals(IntervalList intervals)
    {
        intervals.erase(
            std::remove_if(intervals.begin(), intervals.end(), [](const TimeInterval &i) { return i.empty(); }),
            intervals.end());
        std::sort(intervals.begin(), intervals.end(),
                  [](const TimeInterval &a, const TimeInterval &b) { return a.begin < b.begin; });
        // Merged in place (no second list): the first \e kept entries are the merged ones.
        std::size_t kept = 0;
        for (const TimeInterval &i : intervals)
        {
            if (kept > 0 && i.begin <= intervals[kept - 1].end)
                intervals[kept - 1].end = std::max(intervals[kept - 1].end, i.end);
            else
                intervals[kept++] = i;
        }
        intervals.resize(kept);
        return intervals;
    }

    IntervalList complementWithin(const IntervalList &covered, double lo, double hi)
    {
        IntervalList gaps;
        double cursor = lo;
        for (const TimeInterval &c : covered)
        {
            if (c.end < lo)
                continue;
            if (c.begin > hi)
                break;
            if (c.begin > cursor)
                gaps.push_back({cursor, c.begin});
            cursor = std::max(cursor, c.end);
        }
        if (cursor < hi)
            gaps.push_back({cursor, hi});
        return gaps;
    }

    IntervalList intersectIntervals(const IntervalList &a, const IntervalList &b)
    {
        IntervalList out;
        std::size_t i = 0, j = 0;
        while (i < a.size() && j < b.size())
        {
            const double lo = std::max(a[i].begin, b[j].begin);
            const double hi = std::min(a[i].end, b[j].end);
            if (lo <= hi)
                out.push_back({lo, hi});
            if (a[i].end < b[j].end)
                ++i;
            else
                ++j;
        }
        return out;
    }

    int findInterval(const IntervalList &intervals, double t)
    {
        for (std::size_t k = 0; k < intervals.size(); ++k)
            if (intervals[k].contains(t))
                return static_cast<int>(k);
        return -1;
    }
} // namespace lastmile::timing
