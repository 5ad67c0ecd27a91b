#pragma once

#include <string>
#include <vector>

#include "SampleStatistics.h"

namespace lastmile::viz
{
    /** \brief One box of a box plot: a label under it and its sample. */
    struct BoxGroup
    {
        std::string label;
        std::vector<double> values;
    };

    /** \brief One panel of boxes sharing a value axis. */
    struct BoxPanel
    {
        std::string title; ///< e.g. "total time (s)"
        std::vector<BoxGroup> groups;
    };

    /**
     * \brief Tukey box plots (the paper's Fig. 9), \e columns panels per row: per group a box from
     * q1 to q3 (class 'box'), the median (class 'median'), whiskers to the last values within 1.5 IQR
     * (class 'whisker') and the outliers (class 'outlier'), statistics by boxStats(); a group without
     * values is labelled "no data" and has no box.
     */
    std::string drawBoxPlotSvg(const std::vector<BoxPanel> &panels, int columns, const std::string &title);
} // namespace lastmile::viz
