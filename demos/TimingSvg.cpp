#include "TimingSvg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "SvgCanvas.h"

namespace lastmile::viz
{
    namespace
    {
        std::string format(const char *fmt, double value)
        {
            char buf[64];
            std::snprintf(buf, sizeof(buf), fmt, value);
            return buf;
        }

        /** A panel of the figure: a data box [t0, t1] x [y0, y1] mapped to a figure-unit rectangle. */
        struct Panel
        {
            double t0, t1, y0, y1;     // data range
            double left, bottom, w, h; // figure units (SvgCanvas world coordinates)

            Eigen::Vector2d at(double t, double y) const
            {
                return {left + w * (t - t0) / (t1 - t0), bottom + h * (std::clamp(y, y0, y1) - y0) / (y1 - y0)};
            }
        };

        void frame(SvgCanvas &c, const Panel &p, const std::string &title, const std::string &yLabel)
        {
            c.rect(p.left, p.bottom, p.left + p.w, p.bottom + p.h, "fill='none' stroke='#444' stroke-width='1'");
            c.text({p.left, p.bottom + p.h + 1.5}, title, 13.0, "fill='#111' font-weight='bold'");
            c.text({p.left - 9.0, p.bottom + 0.5 * p.h}, yLabel, 11.0);
            // Five time ticks.
            for (int k = 0; k <= 5; ++k)
            {
                const double t = p.t0 + (p.t1 - p.t0) * k / 5.0;
                const Eigen::Vector2d a = p.at(t, p.y0);
                c.line(a, a + Eigen::Vector2d(0.0, -0.8), "stroke='#444' stroke-width='1'");
                c.text(a + Eigen::Vector2d(-1.2, -2.8), format("%.1f", t), 10.0);
            }
        }

        void valueTicks(SvgCanvas &c, const Panel &p, const std::vector<double> &values)
        {
            for (double y : values)
            {
                const Eigen::Vector2d a = p.at(p.t0, y);
                c.text(a + Eigen::Vector2d(-5.0, -0.4), format("%.2g", y), 10.0);
            }
        }
    } // namespace

    std::string drawTimingSvg(const timing::TimingResult &result, const GeometricPath &path,
                              const timing::MotionLimits &limits)
    {
        const std::size_t n = path.size();
        const bool timed = result.timestamps.size() == n && n >= 2;
        double tStart = timed ? result.timestamps.front() : 0.0;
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

        const Panel nodes{tStart, tEnd, -0.5, static_cast<double>(n) - 0.5, left, 2.0 * profileH + 22.0, width, nodesH};
        frame(c, nodes, "Safe intervals: nodes against time", "node");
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
        valueTicks(c, nodes, {0.0, static_cast<double>(n - 1)});
        if (result.searchTimestamps.size() == n)
        {
            std::vector<Eigen::Vector2d> pts;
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
            for (const Eigen::Vector2d &p : pts)
                c.circle(p, 0.45, "class='timestamp' fill='#1f5fbf' stroke='white' stroke-width='0.5'");
        }

        // Speed and acceleration profiles from the dense trajectory.
        const double vTop = 1.1 * limits.maxSpeed, aTop = 1.2 * limits.maxAccel;
        const Panel speed{tStart, tEnd, 0.0, vTop, left, profileH + 12.0, width, profileH - 4.0};
        const Panel accel{tStart, tEnd, -aTop, aTop, left, 4.0, width, profileH - 4.0};
        frame(c, speed, "Speed (m/s), limit dashed", "v");
        frame(c, accel, "Acceleration (m/s^2), limits dashed", "a");
        const std::string dashed = "stroke='#c9302c' stroke-width='1.2' stroke-dasharray='6,4'";
        c.line(speed.at(tStart, limits.maxSpeed), speed.at(tEnd, limits.maxSpeed), dashed);
        c.line(accel.at(tStart, limits.maxAccel), accel.at(tEnd, limits.maxAccel), dashed);
        c.line(accel.at(tStart, -limits.maxAccel), accel.at(tEnd, -limits.maxAccel), dashed);
        c.line(accel.at(tStart, 0.0), accel.at(tEnd, 0.0), "stroke='#bbb' stroke-width='0.8'");
        valueTicks(c, speed, {0.0, limits.maxSpeed});
        valueTicks(c, accel, {-limits.maxAccel, limits.maxAccel});
        if (timed && !result.trajectory.empty())
        {
            std::vector<Eigen::Vector2d> vs, as;
            for (const TrajectorySample &r : result.trajectory)
            {
                vs.push_back(speed.at(r.t, r.v));
                as.push_back(accel.at(r.t, r.a));
            }
            c.polyline(vs, "stroke='#1f5fbf' stroke-width='1.8'");
            c.polyline(as, "stroke='#1f5fbf' stroke-width='1.8'");
        }
        c.text({left, H - 3.0}, std::string("Timing: ") + timing::toString(result.status) + " - " + result.message,
               12.0);
        return c.str();
    }
} // namespace lastmile::viz
