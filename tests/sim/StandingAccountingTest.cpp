// The simulator's account of what the loop spends while the car stands, on a hand-built run whose
// sums are worked out by hand.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim/Simulator.h"

using namespace lastmile;
using namespace lastmile::sim;

namespace
{
    TrajectorySample row(double t, double s, double v)
    {
        TrajectorySample r;
        r.t = t;
        r.s = s;
        r.v = v;
        return r;
    }

    replanning::CycleReport cycleAt(double t, double cpuMs)
    {
        replanning::CycleReport c;
        c.t = t;
        c.cpuMs = cpuMs;
        return c;
    }
} // namespace

TEST(StandingAccounting, CountsTheCyclesStoodThroughAndTheReplansLaunchedInThem)
{
    // Stands through cycles 0 and 1, drives off in 2, brakes in 3 and stands in 4 (to the last row).
    SimulationResult res;
    res.trace = {row(0.0, 0.0, 0.0),  row(0.1, 0.0, 0.0), row(0.2, 0.0, 0.0),
                 row(0.3, 0.05, 0.5), row(0.4, 0.1, 0.0), row(0.5, 0.1, 0.0)};
    for (int k = 0; k < 5; ++k)
        res.cycles.push_back(cycleAt(0.1 * k, 1.0 + k));
    // Cycle 0 launches a standing replan collected in 1; cycle 2 one while driving, collected in 3;
    // cycle 4 one that is never collected.
    res.cycles[0].replanAttempted = true;
    res.cycles[0].replanBudget = 0.25;
    res.cycles[1].replanCollected = true;
    res.cycles[1].replanCpuMs = 100.0;
    res.cycles[2].replanAttempted = true;
    res.cycles[2].replanBudget = 0.08;
    res.cycles[3].replanCollected = true;
    res.cycles[3].replanCpuMs = 50.0;
    res.cycles[4].replanAttempted = true;
    res.cycles[4].replanBudget = 0.25;
    accountStanding({0, 1, 2, 3, 4}, res);

    EXPECT_NEAR(res.standingTime, 0.3, 1e-12);                            // cycles 0, 1 and 4
    EXPECT_NEAR(res.standingCpuSeconds, 1e-3 * (1 + 2 + 5 + 100), 1e-12); // their own, and cycle 0's replan
    EXPECT_NEAR(res.standingBudgetSeconds, 0.5, 1e-12);                   // cycles 0 and 4
    EXPECT_NEAR(res.standingCpuShare(), 0.108 / 0.3, 1e-12);
    EXPECT_NEAR(res.standingBudgetShare(), 0.5 / 0.3, 1e-12);
}

TEST(StandingAccounting, ARunThatNeverStoodHasNoShare)
{
    SimulationResult res;
    res.trace = {row(0.0, 0.0, 1.0), row(0.1, 0.1, 1.0), row(0.2, 0.2, 1.0)};
    res.cycles = {cycleAt(0.0, 1.0), cycleAt(0.1, 1.0)};
    accountStanding({0, 1}, res);
    EXPECT_EQ(res.standingTime, 0.0);
    EXPECT_EQ(res.standingCpuSeconds, 0.0);
    EXPECT_TRUE(std::isnan(res.standingCpuShare()));
    EXPECT_TRUE(std::isnan(res.standingBudgetShare()));
}
