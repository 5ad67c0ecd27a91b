#pragma once

#include <string>

#include "PlotPanel.h"
#include "lastmile/core/PathNode.h"
#include "lastmile/timing/SegmentMotion.h"
#include "lastmile/timing/TimingResult.h"

namespace lastmile::viz
{
    /**
     * \brief The paper's Fig. 7 for a timing result: a panel of nodes (vertical) against time with
     * every node's collision intervals shaded, the chosen safe interval of each segment as a band
     * between its two nodes, the layered search's timestamps (grey) and the optimised timestamps
     * (dots, class 'timestamp', one per node, joined; a wait at the start is a line at node 0 from the
     * start time to the departure, class 'wait'); below it speed and acceleration against time
     * from the dense trajectory, with the limits as dashed lines.
     *
     * \e path gives the node count and arc lengths (for the labels); a result without timestamps
     * draws the intervals only.
     */
    std::string drawTimingSvg(const timing::TimingResult &result, const GeometricPath &path,
                              const ProfileLimits &limits);
} // namespace lastmile::viz
