#include "SampleStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lastmile::viz
{
    namespace
    {
        double sortedQuantile(const std::vector<double> &v, double q)
        {
            if (v.empty())
                return std::numeric_limits<double>::quiet_NaN();
            const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
            const auto i = static_cast<std::size_t>(std::floor(pos));
            if (i + 1 >= v.size())
                return v.back();
            return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
        }
    } // namespace

    double quantile(std::vector<double> values, double q)
    {
        std::sort(values.begin(), values.end());
        return sortedQuantile(values, q);
    }

    double nearestRankPercentile(std::vector<double> values, double q)
    {
        if (values.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(values.begin(), values.end());
        const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
        const auto i = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
        return values[std::min(i, values.size() - 1)];
    }

    BoxStats boxStats(std::vector<double> values)
    {
        BoxStats b;
        std::sort(values.begin(), values.end());
        b.n = values.size();
        if (values.empty())
            return b;
        b.min = values.front();
        b.max = values.back();
        b.q1 = sortedQuantile(values, 0.25);
        b.median = sortedQuantile(values, 0.5);
        b.q3 = sortedQuantile(values, 0.75);
        const double iqr = b.q3 - b.q1, lo = b.q1 - 1.5 * iqr, hi = b.q3 + 1.5 * iqr;
        b.whiskerLow = b.q1;
        b.whiskerHigh = b.q3;
        for (double v : values)
        {
            if (v < lo || v > hi)
                b.outliers.push_back(v);
            else
            {
                b.whiskerLow = std::min(b.whiskerLow, v);
                b.whiskerHigh = std::max(b.whiskerHigh, v);
            }
        }
        return b;
    }
} // namespace lastmile::viz
