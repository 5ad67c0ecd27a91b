#pragma once

#include <cstddef>
#include <vector>

namespace lastmile::viz
{
    /**
     * \brief The q-quantile (q in [0, 1]) by linear interpolation between order statistics
     * (Hyndman and Fan's type 7, numpy's and R's default): position q (n - 1) in the sorted sample.
     * NaN for an empty sample.
     */
    double quantile(std::vector<double> values, double q);

    /**
     * \brief The nearest-rank percentile: the smallest sample value with at least a fraction q of the
     * sample at or below it (the conservative choice for p99 of cycle times). NaN for an empty sample.
     */
    double nearestRankPercentile(std::vector<double> values, double q);

    /** \brief The five numbers of a Tukey box plot and its outliers. */
    struct BoxStats
    {
        std::size_t n{0};
        double min{0.0}, q1{0.0}, median{0.0}, q3{0.0}, max{0.0};
        double whiskerLow{0.0};       ///< smallest value >= q1 - 1.5 IQR
        double whiskerHigh{0.0};      ///< largest value <= q3 + 1.5 IQR
        std::vector<double> outliers; ///< values beyond the whiskers, sorted
    };

    /** \brief Box-plot statistics: quartiles by quantile() (type 7), whiskers at 1.5 IQR (Tukey). */
    BoxStats boxStats(std::vector<double> values);
} // namespace lastmile::viz
