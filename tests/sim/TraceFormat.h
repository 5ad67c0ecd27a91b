#pragma once

// The trajectory-format rules of docs/formats.md section 2, for the tests that read trace.csv.
#include <cmath>

#include <gtest/gtest.h>

#include "lastmile/core/Scenario.h"
#include "lastmile/core/Trajectory.h"

namespace lastmile::test
{
    /** The trajectory-format rules of docs/formats.md section 2, checked on the file's rows. */
    inline void expectTraceFormat(const Trajectory &trace, const VehicleParams &vehicle)
    {
        ASSERT_FALSE(trace.empty());
        EXPECT_EQ(trace.front().t, 0.0);
        for (const TrajectorySample &r : trace) // as a strict checker of the file reads it: no tolerance
            ASSERT_LE(std::abs(r.a), vehicle.maxAccel) << "t " << r.t;
        for (std::size_t i = 1; i < trace.size(); ++i)
        {
            const TrajectorySample &p = trace[i - 1], &q = trace[i];
            ASSERT_GT(q.t, p.t) << "row " << i;
            ASSERT_LE(q.t - p.t, 0.1 + 1e-12) << "row " << i;
            ASSERT_GE(q.s, p.s) << "row " << i;
            ASSERT_LE(q.s - p.s, 0.1 + 1e-12) << "row " << i;
            ASSERT_LE(std::hypot(q.x - p.x, q.y - p.y), q.s - p.s + 1e-6) << "row " << i; // driven, not jumped
        }
    }
} // namespace lastmile::test
