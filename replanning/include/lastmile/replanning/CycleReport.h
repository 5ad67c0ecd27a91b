#pragma once

#include <string>

namespace lastmile::replanning
{
    /** \brief What one cycle decided: the trajectory the caller now executes is of this kind. */
    enum class CycleOutcome
    {
        Timed,     ///< the remaining path was re-timed safely
        Kept,      ///< timing failed; the last trajectory is still clear of the predictions and is kept
        Braking,   ///< timing failed and the last trajectory is not clear: braking to a stop along the path
        Replanned, ///< a replanned path from the current state, timed safely (or its first part, then a stop)
        Warmup,    ///< standing at the start while the tracker confirms its first tracks
        Escaping,  ///< no safe timing and standing is not clear either: the motion with the largest predicted clearance
    };

    /** \brief "timed", "kept", "braking", "replanned", "warmup", "escaping". */
    const char *toString(CycleOutcome outcome);

    /** \brief The record of one cycle. */
    struct CycleReport
    {
        double t{0.0};
        CycleOutcome outcome{CycleOutcome::Timed};
        /** Why the cycle ended with this outcome, one sentence for a log. */
        std::string reason;
        double planningMs{0.0};      ///< wall time of the cycle's tracking, timing and replanning
        int tracks{0};               ///< confirmed tracks
        bool replanAttempted{false}; ///< a path replan was launched (it runs until a later cycle collects it)
        bool phantom{false};         ///< an occlusion phantom was among the predictions (occlusion only)
        double cpuMs{0.0};           ///< this thread's CPU time in the cycle (a wait for a replan uses none)
        double replanBudget{0.0};    ///< planning budget of the replan launched in this cycle, s (0: none)
        bool replanCollected{false}; ///< a background replan was collected in this cycle
        double replanMs{0.0};        ///< wall time of the background replan collected in this cycle
        double replanCpuMs{0.0};     ///< CPU time of the background replan collected in this cycle
        bool escape{false};          ///< an escape replan (not provably clear, but clearer than standing) was adopted
    };
} // namespace lastmile::replanning
