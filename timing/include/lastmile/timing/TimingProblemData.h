#pragma once

#include <vector>

#include "lastmile/timing/SegmentMotion.h"
#include "lastmile/timing/TimeInterval.h"

namespace lastmile::timing
{
    /**
     * \brief The timing problem in the form the search, the optimiser and the verifier share:
     * segment lengths, every segment's safe intervals, the start state and the limits.
     *
     * Node i has timestamp t_i and speed v_i; t_0 = startTime and v_0 = startSpeed are given and the
     * car arrives at rest at the last node (v_{n-1} = 0). Segment i joins nodes i and i + 1.
     */
    struct TimingProblemData
    {
        std::vector<double> segmentLengths;    ///< n - 1 values, m, all > 0
        std::vector<IntervalList> segmentSafe; ///< n - 1 lists of safe intervals
        double startTime{0.0};                 ///< s
        double startSpeed{0.0};                ///< m/s
        double horizonEnd{60.0};               ///< s
        MotionLimits limits;                   ///< the true limits (the verifier's)
        double minimumTime{0.0};               ///< obstacle-free minimum traversal time, s
        /** Multiplies the paper's w_a (1 = the paper; small values make the objective time-only). */
        double accelerationWeightScale{1.0};

        std::size_t nodeCount() const { return segmentLengths.size() + 1; }
        /** \brief The paper's w_t = 1 / t_min^2. */
        double timeWeight() const { return 1.0 / (minimumTime * minimumTime); }
        /** \brief The paper's w_a = 1 / ((n - 2) a_max^2) (n - 2 clamped to >= 1), times accelerationWeightScale. */
        double accelerationWeight() const;
    };

    /** \brief Per node: the time window allowed by the chosen interval sequence. */
    struct NodeTimeBounds
    {
        std::vector<double> lower;
        std::vector<double> upper;
    };

    /**
     * \brief The node windows implied by choosing interval \e sequence[i] of every segment i:
     * t_i in J_{i-1} and in J_i, so [t_i, t_{i+1}] lies in J_i.
     */
    NodeTimeBounds boundsForSequence(const TimingProblemData &data, const std::vector<int> &sequence);

    /**
     * \brief The objective w_t (t_{n-1} - t_0)^2 + w_a sum_i (a_start,i^2 + a_end,i^2) / 2 (each segment's
     * two end accelerations stand for the paper's node acceleration a_i).
     */
    double timingCost(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v);
} // namespace lastmile::timing
