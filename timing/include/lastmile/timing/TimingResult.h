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

        std::vector<double> timestamps;    ///< per node, s
        std::vector<double> speeds;        ///< per node, m/s
        std::vector<int> intervalSequence; ///< per segment: the chosen safe interval
        lastmile::Trajectory trajectory;   ///< dense rows, <= 0.1 s and <= 0.1 m apart

        std::vector<IntervalList> nodeSafeIntervals;    ///< per node (for pictures; TimingOptions::nodeIntervals)
        std::vector<IntervalList> segmentSafeIntervals; ///< per segment (the constraints)
        std::vector<double> searchTimestamps;           ///< the layered search's timing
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
