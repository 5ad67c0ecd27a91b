#pragma once

#include <ctime>

namespace lastmile
{
    /** \brief CPU time of \e clock (CLOCK_THREAD_CPUTIME_ID, CLOCK_PROCESS_CPUTIME_ID, ...), s. */
    inline double cpuSeconds(clockid_t clock)
    {
        timespec ts{};
        clock_gettime(clock, &ts);
        return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    }

    /** \brief CPU time of the calling thread, s: a computation's own cost on a machine shared with other work. */
    inline double threadCpuSeconds()
    {
        return cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    }
} // namespace lastmile
