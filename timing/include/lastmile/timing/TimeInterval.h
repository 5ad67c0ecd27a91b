#pragma once

#include <vector>

namespace lastmile::timing
{
    /** \brief A closed time interval [begin, end], s. Empty when end < begin. */
    struct TimeInterval
    {
        double begin{0.0};
        double end{0.0};

        bool empty() const { return end < begin; }
        double length() const { return end - begin; }
        bool contains(double t) const { return begin <= t && t <= end; }
        /** \brief True when [a, b] lies inside this interval. */
        bool contains(double a, double b) const { return begin <= a && b <= end; }
    };

    /** \brief A sorted list of disjoint intervals. */
    using IntervalList = std::vector<TimeInterval>;

    /** \brief Sort and merge overlapping or touching intervals; empty ones are dropped. */
    IntervalList mergeIntervals(IntervalList intervals);

    /**
     * \brief The complement of the union of \e covered within [lo, hi]: the maximal gaps.
     * Zero-length gaps (two collision intervals that touch) are dropped.
     */
    IntervalList complementWithin(const IntervalList &covered, double lo, double hi);

    /** \brief Intersection of two sorted disjoint lists. */
    IntervalList intersectIntervals(const IntervalList &a, const IntervalList &b);

    /** \brief Index of the interval containing \e t, or -1. */
    int findInterval(const IntervalList &intervals, double t);
} // namespace lastmile::timing
