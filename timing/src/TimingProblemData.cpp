#include "lastmile/timing/TimingProblemData.h"

#include <algorithm>

namespace lastmile::timing
{
    double TimingProblemData::accelerationWeight() const
    {
        const double n = static_cast<double>(nodeCount());
        return accelerationWeightScale / (std::max(1.0, n - 2.0) * limits.maxAccel * limits.maxAccel);
    }

    double TimingProblemData::latestDeparture() const
    {
        if (startSpeed != 0.0)
            return startTime; // a moving car cannot stop instantly
        const int k = findInterval(startPoseSafe, startTime);
        return k < 0 ? startTime : std::min(horizonEnd, startPoseSafe[static_cast<std::size_t>(k)].end);
    }

    NodeTimeBounds boundsForSequence(const TimingProblemData &data, const std::vector<int> &sequence)
    {
        const std::size_t n = data.nodeCount();
        NodeTimeBounds b;
        b.lower.assign(n, data.startTime);
        b.upper.assign(n, data.horizonEnd);
        for (std::size_t i = 0; i + 1 < n; ++i)
        {
            const TimeInterval &J = data.segmentSafe[i][static_cast<std::size_t>(sequence[i])];
            for (std::size_t node : {i, i + 1})
            {
                b.lower[node] = std::max(b.lower[node], J.begin);
                b.upper[node] = std::min(b.upper[node], J.end);
            }
        }
        b.upper[0] = std::min(b.upper[0], data.latestDeparture());
        return b;
    }

    double timingCost(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v)
    {
        const double T = t.back() - data.startTime;
        double acc = 0.0;
        for (std::size_t i = 0; i + 1 < t.size(); ++i)
        {
            const SegmentMotion m = segmentMotion(data, i, t, v);
            const double as = m.startAcceleration(), ae = m.endAcceleration();
            acc += 0.5 * (as * as + ae * ae);
        }
        return data.timeWeight() * T * T + data.accelerationWeight() * acc;
    }
} // namespace lastmile::timing
