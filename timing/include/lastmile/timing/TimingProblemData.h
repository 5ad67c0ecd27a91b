#pragma once

#include <algorithm>
#include <vector>

#include "lastmile/timing/SegmentMotion.h"
#include "lastmile/timing/TimeInterval.h"

namespace lastmile::timing
{
    /**
     * \brief The timing problem in the form the search, the optimiser and the verifier share:
     * segment lengths, every segment's safe intervals, the start state and the limits.
     *
     * Node i has timestamp t_i and speed v_i; v_0 = startSpeed is given and the car arrives at rest at
     * the last node (v_{n-1} = 0). Segment i joins nodes i and i + 1. t_0 is the departure time: the
     * start time, or, for a car at rest, any later time up to latestDeparture(): the car then stands at
     * the start pose from startTime to t_0 (the wait counts in the time cost, which runs from startTime).
     *
     * Reversing: segment i may be driven backwards (reverse[i]); a node between segments of different
     * directions is a cusp. The problem is in speed magnitudes along the arc length: a reversed
     * segment has the speed limit maxReverseSpeed, a cusp node has speed 0, and t_k of a cusp k is the
     * arrival there: the car stands still for cuspDwell and drives segment k over [t_k + cuspDwell,
     * t_{k+1}] (segmentMotion()). Segment k's safe interval holds the whole [t_k, t_{k+1}], standstill
     * included. A segment may also have a speed limit of its own (speedLimits), below its direction's.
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
        /**
         * Safe intervals of the start pose (node 0's footprint, standing): where a car at rest may wait
         * before segment 0. TimingPlanner::buildProblem fills them only when the start speed is 0 and
         * segment 0 opens again after the start time (otherwise a wait cannot help); empty: no wait.
         */
        IntervalList startPoseSafe;
        std::vector<bool> reverse;   ///< per segment: driven backwards (empty: every segment forward)
        double maxReverseSpeed{0.0}; ///< m/s, the speed limit of reversed segments (the true one)
        double cuspDwell{0.0};       ///< s, standstill at every cusp
        /** Per segment: a speed limit below the direction's (PathNode::speedLimit; empty: none). */
        std::vector<double> speedLimits;

        std::size_t nodeCount() const { return segmentLengths.size() + 1; }
        /** \brief Whether segment \e i is driven backwards. */
        bool reversed(std::size_t i) const { return !reverse.empty() && reverse[i]; }
        /** \brief Whether node \e k is a cusp: an inner node between segments of different directions. */
        bool isCusp(std::size_t k) const { return k > 0 && k + 1 < nodeCount() && reversed(k) != reversed(k - 1); }
        /** \brief Whether the car is at rest at node \e k: a cusp or the last node. */
        bool atRest(std::size_t k) const { return k + 1 == nodeCount() || isCusp(k); }
        /** \brief The speed limit of segment \e i's direction (the true one). */
        double directionMaxSpeed(std::size_t i) const { return reversed(i) ? maxReverseSpeed : limits.maxSpeed; }
        /** \brief Segment \e i's speed limit (the true one): its direction's, or its own where lower. */
        double maxSpeed(std::size_t i) const
        {
            return speedLimits.empty() ? directionMaxSpeed(i) : std::min(directionMaxSpeed(i), speedLimits[i]);
        }
        /** \brief Standstill at the start of segment \e i before it is driven: cuspDwell after a cusp, else 0. */
        double dwell(std::size_t i) const { return isCusp(i) ? cuspDwell : 0.0; }
        /** \brief The paper's w_t = 1 / t_min^2. */
        double timeWeight() const { return 1.0 / (minimumTime * minimumTime); }
        /** \brief The paper's w_a = 1 / ((n - 2) a_max^2) (n - 2 clamped to >= 1), times accelerationWeightScale. */
        double accelerationWeight() const;
        /**
         * \brief Latest departure time t_0: the end of the start pose's safe interval that contains
         * startTime (at most horizonEnd); startTime when the car cannot wait (it is moving, or
         * startPoseSafe is empty or does not contain startTime).
         */
        double latestDeparture() const;
    };

    /** \brief The motion of segment \e i of a timing: from t_i (after its dwell) to t_{i+1}, speeds v_i to v_{i+1}. */
    inline SegmentMotion segmentMotion(const TimingProblemData &data, std::size_t i, const std::vector<double> &t,
                                       const std::vector<double> &v)
    {
        return {data.segmentLengths[i], t[i + 1] - t[i] - data.dwell(i), v[i], v[i + 1]};
    }

    /** \brief Per node: the time window allowed by the chosen interval sequence. */
    struct NodeTimeBounds
    {
        std::vector<double> lower;
        std::vector<double> upper;
    };

    /**
     * \brief The node windows implied by choosing interval \e sequence[i] of every segment i:
     * t_i in J_{i-1} and in J_i, so [t_i, t_{i+1}] lies in J_i. Node 0's window is the departure's:
     * [max(startTime, J_0 begin), min(J_0 end, latestDeparture())].
     */
    NodeTimeBounds boundsForSequence(const TimingProblemData &data, const std::vector<int> &sequence);

    /**
     * \brief The objective w_t (t_{n-1} - startTime)^2 + w_a sum_i (a_start,i^2 + a_end,i^2) / 2 (each segment's
     * two end accelerations stand for the paper's node acceleration a_i).
     */
    double timingCost(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v);
} // namespace lastmile::timing
