#pragma once

#include <ompl/geometric/planners/informedtrees/BITstar.h>

namespace lastmile::bench
{
    /**
     * \brief OMPL's BIT* without planner progress properties. ompl::tools::Benchmark reads a planner's
     * progress properties from a second thread while solve() runs; BIT*'s vertex and sample counts
     * (OMPL 1.5.2) walk its nearest-neighbour structure without a lock while the planner prunes and
     * rebuilds it, a data race that now and then crashes the process. Without the properties the
     * Benchmark starts no such thread; the planner itself is unchanged.
     */
    class BITstarWithoutProgress : public ompl::geometric::BITstar
    {
    public:
        explicit BITstarWithoutProgress(const ompl::base::SpaceInformationPtr &si) : ompl::geometric::BITstar(si)
        {
            plannerProgressProperties_.clear();
        }
    };
} // namespace lastmile::bench
