#include "BoxPlotSvg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "PlotPanel.h"
#include "SvgCanvas.h"

namespace lastmile::viz
{
    namespace
    {
        // Pixel units (the canvas maps 1 unit to 1 pixel, y up).
        constexpr double PANEL_W = 440.0, PANEL_H = 230.0, MARGIN_L = 60.0, MARGIN_B = 40.0, MARGIN_T = 34.0,
                         GAP = 20.0, TITLE_H = 30.0;

        void drawPanel(SvgCanvas &c, const BoxPanel &panel, double left, double bottom)
        {
            std::vector<BoxStats> stats;
            double lo = INFINITY, hi = -INFINITY;
            for (const BoxGroup &g : panel.groups)
            {
                stats.push_back(boxStats(g.values));
                for (double v : g.values)
                {
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            }
            if (!(hi >= lo))
                lo = 0.0, hi = 1.0;
            // Values equal up to rounding (two runs of the same length) get the padding of equal ones.
            const bool spread = hi - lo > 1e-9 * std::max(1.0, std::abs(hi));
            const double pad = spread ? 0.08 * (hi - lo) : std::max(1.0, 0.1 * std::abs(hi));
            lo -= pad;
            hi += pad;
            const std::size_t n = std::max<std::size_t>(panel.groups.size(), 1);
            const PlotPanel p{0.0, static_cast<double>(n), lo, hi, left, bottom, PANEL_W, PANEL_H};
            c.rect(p.left, p.bottom, p.left + p.w, p.bottom + p.h, "fill='none' stroke='#444' stroke-width='1'");
            c.text({p.left, p.bottom + p.h + 8.0}, panel.title, 13.0, "fill='#111' font-weight='bold'");
            for (double y : niceTicks(lo, hi, 5))
            {
                const Eigen::Vector2d a = p.at(0.0, y);
                c.line(a, {p.left + p.w, a.y()}, "stroke='#eee' stroke-width='1'");
                c.line(a, a - Eigen::Vector2d(4.0, 0.0), "stroke='#444' stroke-width='1'");
                c.text(a - Eigen::Vector2d(48.0, 4.0), formatNumber("%.4g", y), 11.0);
            }
            const double boxW = std::min(40.0, 0.5 * PANEL_W / static_cast<double>(n));
            for (std::size_t i = 0; i < panel.groups.size(); ++i)
            {
                const BoxStats &b = stats[i];
                const double x = static_cast<double>(i) + 0.5;
                const Eigen::Vector2d base = p.at(x, lo);
                const std::string label = panel.groups[i].label;
                c.text(base + Eigen::Vector2d(-3.2 * static_cast<double>(label.size()), -16.0), label, 11.0);
                if (b.n == 0)
                {
                    c.text(base + Eigen::Vector2d(-20.0, 0.4 * PANEL_H), "no data", 10.0, "fill='#999'");
                    continue;
                }
                c.text(base + Eigen::Vector2d(-3.2 * 4.0, -30.0), "n=" + std::to_string(b.n), 9.0, "fill='#666'");
                const double cx = p.at(x, lo).x(), xl = cx - 0.5 * boxW, xr = cx + 0.5 * boxW;
                const std::string whisker = "class='whisker' stroke='#333' stroke-width='1.2'";
                c.line({cx, p.at(x, b.whiskerLow).y()}, {cx, p.at(x, b.q1).y()}, whisker);
                c.line({cx, p.at(x, b.q3).y()}, {cx, p.at(x, b.whiskerHigh).y()}, whisker);
                c.line({cx - 0.25 * boxW, p.at(x, b.whiskerLow).y()}, {cx + 0.25 * boxW, p.at(x, b.whiskerLow).y()},
                       whisker);
                c.line({cx - 0.25 * boxW, p.at(x, b.whiskerHigh).y()}, {cx + 0.25 * boxW, p.at(x, b.whiskerHigh).y()},
                       whisker);
                // A box of zero height (all values equal) still shows as a thin rectangle.
                const double y1 = p.at(x, b.q1).y(), y3 = std::max(p.at(x, b.q3).y(), y1 + 1.0);
                c.rect(xl, y1, xr, y3, "class='box' fill='#9ecae1' stroke='#2166ac' stroke-width='1.2'");
                c.line({xl, p.at(x, b.median).y()}, {xr, p.at(x, b.median).y()},
                       "class='median' stroke='#b2182b' stroke-width='2'");
                for (double o : b.outliers)
                    c.circle(p.at(x, o), 2.5, "class='outlier' fill='none' stroke='#333' stroke-width='1'");
            }
        }
    } // namespace

    std::string drawBoxPlotSvg(const std::vector<BoxPanel> &panels, int columns, const std::string &title)
    {
        if (columns < 1)
            throw std::invalid_argument("drawBoxPlotSvg: columns must be >= 1");
        const std::size_t cols = static_cast<std::size_t>(columns);
        const std::size_t rows = std::max<std::size_t>((panels.size() + cols - 1) / cols, 1);
        const double cellW = MARGIN_L + PANEL_W + GAP, cellH = MARGIN_B + PANEL_H + MARGIN_T;
        const double W = static_cast<double>(cols) * cellW + GAP, H = static_cast<double>(rows) * cellH + TITLE_H;
        SvgCanvas c(0.0, 0.0, W, H, W);
        c.text({GAP, H - 20.0}, title, 14.0, "fill='#111' font-weight='bold'");
        for (std::size_t k = 0; k < panels.size(); ++k)
        {
            const std::size_t row = k / cols, col = k % cols;
            drawPanel(c, panels[k], static_cast<double>(col) * cellW + MARGIN_L,
                      H - TITLE_H - static_cast<double>(row + 1) * cellH + MARGIN_B);
        }
        return c.str();
    }
} // namespace lastmile::viz
