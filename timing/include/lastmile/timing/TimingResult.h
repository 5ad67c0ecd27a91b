#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Trajectory.h"
#include "lastmile/timing/TimeInterval.h"

namespace lastmile::timing
{
    /** \brief What plan() achieved. */
    enum class TimingStatus
    {
        Optimal,          ///< the optimiser's timing for the chosen interval sequence; verified
        FeasibleFallback, ///< the layered search's timing (optimiser failed verification or was disabled); verified
        NoSafeTiming,     ///< no safe, dynamically feasible timing found; blockingNode says where it stops
        InvalidInput      ///< bad path, vehicle, start state or option; message says which
    };

    /** \brief "optimal", "feasible_fallback", "no_safe_timing", "invalid_input". */
    const char *toString(TimingStatus status);

    /** \brief A timing result: the timestamps, the dense trajectory and what led to them. */
    struct TimingResult
    {
        TimingStatus status{TimingStatus::InvalidInput};
        std::string message;
        int blockingNode{-1}; ///< NoSafeTiming: the first node that cannot be reached safely

        /**
         * Per node, s: when the car is at node i, leaving it (arriving at the last). timestamps[0] is the
         * departure time (departureTime): the start time, unless the car, at rest, waits at the start
         * pose first; the start time is then trajectory.front().t. (timestamps, speeds) stay a complete
         * timing of the path: segment i is driven from timestamps[i] to timestamps[i + 1]. At a cusp k,
         * timestamps[k] is the arrival: the car stands there for TimingOptions::cuspDwell, then drives on.
         */
        std::vector<double> timestamps;
        std::vector<double> speeds; ///< per node, m/s, magnitudes (the trajectory's v is signed); 0 at cusps
        /**
         * When the car leaves the start pose, s (= timestamps[0] when a timing was returned): the start
         * time, or later when a car at rest waits there first (it stands still from the start time until
         * then; only at rest: a moving car departs at the start time).
         */
        double departureTime{0.0};
        double startTime{0.0};             ///< StartMotion::time, s (the time cost runs from it, a wait included)
        std::vector<int> intervalSequence; ///< per segment: the chosen safe interval
        /** Dense rows, <= 0.1 s and <= 0.1 m apart, from the start time (at rest at the start pose while it waits). */
        lastmile::Trajectory trajectory;

        std::vector<IntervalList> nodeSafeIntervals;    ///< per node (for pictures; TimingOptions::nodeIntervals)
        std::vector<IntervalList> segmentSafeIntervals; ///< per segment (the constraints)
        std::vector<double> searchTimestamps;           ///< the layered search's timing ([0]: its departure)
        std::vector<double> searchSpeeds;

        double cost{0.0};        ///< objective of the returned timing
        double searchCost{0.0};  ///< objective of the search's timing
        double minimumTime{0.0}; ///< obstacle-free minimum traversal time, s
        double maxViolation{0.0};
        int outerIterations{0};
        int ceresIterations{0};

        /** \brief True when a timing was returned (Optimal or FeasibleFallback). */
        bool ok() const { return status == TimingStatus::Optimal || status == TimingStatus::FeasibleFallback; }
    };
} // namespace lastmile::timing
