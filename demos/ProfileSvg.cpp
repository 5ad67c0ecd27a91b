#include "ProfileSvg.h"

#include <algorithm>
#include <cmath>

#include "SvgCanvas.h"

namespace lastmile::viz
{
    namespace
    {
        constexpr double LEFT = 12.0, WIDTH = 84.0, PROFILE_H = 20.0, BOTTOM = 4.0;
    }

    ProfileLayout profileLayout(const Trajectory &trace, const ProfileLimits &limits)
    {
        ProfileLayout layout;
        const double t0 = trace.empty() ? 0.0 : trace.front().t;
        const double t1 = trace.empty() ? 1.0 : std::max(trace.back().t, t0 + 1e-3);
        layout.height = BOTTOM + 2.0 * PROFILE_H + 12.0;
        layout.panels = speedAccelPanels(t0, t1, limits, LEFT, BOTTOM, WIDTH, PROFILE_H);
        return layout;
    }

    std::string drawProfileSvg(const Trajectory &trace, const ProfileLimits &limits, const std::string &title)
    {
        const ProfileLayout layout = profileLayout(trace, limits);
        SvgCanvas c(0.0, 0.0, layout.width, layout.height, layout.width * layout.pixelsPerUnit);
        const PlotPanel &sp = layout.panels.speed;
        drawSpeedAccelPanels(c, trace, sp.t0, sp.t1, limits, LEFT, BOTTOM, WIDTH, PROFILE_H,
                             "class='speed' stroke='#1f5fbf' stroke-width='1.5'",
                             "class='accel' stroke='#1f5fbf' stroke-width='1.5'");
        c.text({LEFT, layout.height - 2.5}, title, 12.0);
        c.text({LEFT + WIDTH - 8.0, BOTTOM - 3.4}, "t (s)", 10.0);
        return c.str();
    }
} // namespace lastmile::viz
