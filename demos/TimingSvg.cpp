#include "TimingSvg.h"

#include <algorithm>

#include "PlotPanel.h"
#include "SvgCanvas.h"

namespace lastmile::viz
{
    std::string drawTimingSvg(const timing::TimingResult &result, const GeometricPath &path,
                              const ProfileLimits &limits)
    {
        const std::size_t n = path.size();
        const bool timed = result.timestamps.size() == n && n >= 2;
        // A car at rest may wait at the start: the timing then begins at the start time (its first row),
        // before timestamps[0], the departure.
        const double tBegin = timed && !result.trajectory.empty()
                                  ? std::min(result.trajectory.front().t, result.timestamps.front())
                                  : (timed ? result.timestamps.front() : 0.0);
        double tStart = tBegin;
        double tEnd = timed ? result.timestamps.back() : 10.0;
        for (const timing::IntervalList &list : result.nodeSafeIntervals)
            if (!list.empty())
                tStart = std::min(tStart, list.front().begin);
        if (!timed && !result.nodeSafeIntervals.empty() && !result.nodeSafeIntervals.front().empty())
            tEnd = std::min(result.nodeSafeIntervals.front().back().end, tStart + 60.0);
        tEnd = tStart + std::max(1e-3, 1.1 * (tEnd - tStart));

        // Figure units: 100 wide; panels stacked (speed and acceleration below the interval panel).
        const double W = 100.0, left = 12.0, width = 84.0;
        const double nodesH = std::clamp(2.0 * static_cast<double>(n), 30.0, 70.0), profileH = 20.0;
        const double H = nodesH + 2.0 * profileH + 30.0;
        SvgCanvas c(0.0, 0.0, W, H, 900.0);
        c.rect(0.0, 0.0, W, H, "fill='white'");

        const PlotPanel nodes{tStart, tEnd,  -0.5, static_cast<double>(n) - 0.5, left, 2.0 * profileH + 22.0,
                              width,  nodesH};
        drawPanelFrame(c, nodes, "Safe intervals: nodes against time", "node");
        // Collision intervals of every node: the complement of its safe intervals, shaded.
        for (std::size_t i = 0; i < result.nodeSafeIntervals.size() && i < n; ++i)
        {
            double cursor = tStart;
            auto shade = [&](double a, double b)
            {
                if (b <= a)
                    return;
                const Eigen::Vector2d p = nodes.at(a, i - 0.4), q = nodes.at(b, i + 0.4);
                c.rect(p.x(), p.y(), q.x(), q.y(), "class='collision' fill='#d9534f' fill-opacity='0.55'");
            };
            for (const timing::TimeInterval &J : result.nodeSafeIntervals[i])
            {
                shade(cursor, std::min(J.begin, tEnd));
                cursor = std::max(cursor, J.end);
            }
            shade(cursor, tEnd);
        }
        // The chosen interval of every segment: a band between its two nodes.
        for (std::size_t i = 0; i < result.intervalSequence.size() && i < result.segmentSafeIntervals.size(); ++i)
        {
            const int k = result.intervalSequence[i];
            if (k < 0 || static_cast<std::size_t>(k) >= result.segmentSafeIntervals[i].size())
                continue;
            const timing::TimeInterval &J = result.segmentSafeIntervals[i][static_cast<std::size_t>(k)];
            const Eigen::Vector2d p = nodes.at(std::max(J.begin, tStart), i + 0.3),
                                  q = nodes.at(std::min(J.end, tEnd), i + 0.7);
            c.rect(p.x(), p.y(), q.x(), q.y(), "class='chosen' fill='#5cb85c' fill-opacity='0.45'");
        }
        drawValueTicks(c, nodes, {0.0, static_cast<double>(n - 1)});
        if (result.searchTimestamps.size() == n)
        {
            std::vector<Eigen::Vector2d> pts;
            if (timed && tBegin < result.searchTimestamps.front()) // the search's wait at node 0
                pts.push_back(nodes.at(tBegin, 0.0));
            for (std::size_t i = 0; i < n; ++i)
                pts.push_back(nodes.at(result.searchTimestamps[i], static_cast<double>(i)));
            c.polyline(pts, "stroke='#888' stroke-width='1.5' stroke-dasharray='4,3'");
        }
        if (timed)
        {
            std::vector<Eigen::Vector2d> pts;
            for (std::size_t i = 0; i < n; ++i)
                pts.push_back(nodes.at(result.timestamps[i], static_cast<double>(i)));
            c.polyline(pts, "stroke='#1f5fbf' stroke-width='2'");
            // The wait at the start pose, from the start time to the departure timestamps[0].
            if (tBegin < result.timestamps.front())
                c.line(nodes.at(tBegin, 0.0), pts.front(), "class='wait' stroke='#1f5fbf' stroke-width='3'");
            for (const Eigen::Vector2d &p : pts)
                c.circle(p, 0.45, "class='timestamp' fill='#1f5fbf' stroke='white' stroke-width='0.5'");
        }

        // Speed and acceleration profiles from the dense trajectory.
        drawSpeedAccelPanels(c, timed ? result.trajectory : Trajectory{}, tStart, tEnd, limits, left, 4.0, width,
                             profileH);
        c.text({left, H - 3.0}, std::string("Timing: ") + timing::toString(result.status) + " - " + result.message,
               12.0);
        return c.str();
    }
} // namespace lastmile::viz
