#pragma once

#include <vector>

#include "lastmile/timing/TimingProblemData.h"

namespace lastmile::timing
{
    /** \brief Settings of the layered interval search. */
    struct IntervalSearchOptions
    {
        /** Speeds are bucketed on this many levels in [0, vmax]; the earliest arrival per bucket is kept. */
        int speedLevels{8};
        /** Relative margin by which the search stays inside the limits (so its timing verifies). */
        double limitMargin{1e-6};
        /**
         * A car at rest may also leave the start later: layer 0 gets departures at the openings of
         * segment 0's safe intervals while the start pose stays safe (TimingProblemData::latestDeparture).
         * false: it leaves at the start time (the behaviour before the wait existed).
         */
        bool waitAtStart{true};
    };

    /** \brief At most this many later departures (the earliest openings of segment 0) join layer 0. */
    constexpr int MAX_START_DEPARTURES = 4;

    /** \brief What the search found: a feasible timing and its interval sequence, or the blocking node. */
    struct IntervalSearchResult
    {
        bool found{false};
        /** First node no safe, dynamically feasible arrival reaches (when !found). */
        int blockingNode{-1};
        std::vector<double> t;     ///< per node; t[0] is the departure (the start time unless the car waits there)
        std::vector<double> v;     ///< per node
        std::vector<int> sequence; ///< per segment: index of the safe interval that holds [t_i, t_{i+1}]
    };

    /**
     * \brief The paper's layered search over safe intervals, with the vehicle's dynamics.
     *
     * Layer i holds the states (t_i, v_i) with which the car can reach node i. Layer 0 holds the
     * start (startTime, startSpeed) when segment 0 is safe then and, for a car at rest, departures
     * (t_d, 0) at the openings of segment 0's later safe intervals up to latestDeparture() (at most
     * MAX_START_DEPARTURES): the car stands at the start pose until t_d. A state lies in
     * exactly one safe interval J of segment i (the child interval); it is expanded through
     * segment i to end speeds on a grid (plus the extreme reachable ones and the current speed),
     * each with the shortest feasible duration and with the durations that arrive exactly when a
     * later safe interval of segment i + 1 opens (slowing down to let an obstacle pass). An
     * arrival is kept only if [t_i, t_{i+1}] stays inside J, i.e. the child overlaps its parent
     * long enough for the car to pass; the child window is thereby trimmed to what the parent
     * allows. Per (interval, speed bucket) the earliest arrival wins; at the last layer the
     * earliest arrival at rest is backtracked to the interval sequence.
     *
     * On a reversing path every cusp is a rest node like the goal (target speed 0, the stop condition
     * measured to it), each segment keeps its direction's speed limit, and durations out of a cusp
     * start after its dwell.
     *
     * Every returned timing satisfies the limits of SegmentMotion (shrunk by limitMargin) and the
     * safe intervals by construction. Because waiting needs v = 0, "earliest arrival dominates"
     * does not hold exactly: the search is a heuristic over sequences (tested against brute force).
     */
    class LayeredIntervalSearch
    {
    public:
        explicit LayeredIntervalSearch(const IntervalSearchOptions &options = {});

        /**
         * \brief Search; with \e sequence the choice of interval per segment is forced (used to find a
         * feasible start for a given sequence).
         */
        IntervalSearchResult search(const TimingProblemData &data, const std::vector<int> *sequence = nullptr) const;

    private:
        IntervalSearchOptions options_;
    };
} // namespace lastmile::timing
