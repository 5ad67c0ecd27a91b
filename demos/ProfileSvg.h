#pragma once

#include <string>

#include "PlotPanel.h"
#include "lastmile/core/Trajectory.h"

namespace lastmile::viz
{
    /** \brief Where drawProfileSvg() puts its panels: figure units, and pixels per figure unit. */
    struct ProfileLayout
    {
        double width{100.0}, height{0.0};
        double pixelsPerUnit{9.0};
        SpeedAccelPanels panels;
    };

    /** \brief The layout drawProfileSvg() uses for this trace and these limits. */
    ProfileLayout profileLayout(const Trajectory &trace, const ProfileLimits &limits);

    /**
     * \brief Signed speed and acceleration of a driven trace against time, the limits as dashed lines
     * (the same panels as the timing picture's); the curves are the polylines of class 'speed' and
     * 'accel' with one vertex per trace row. \e title goes above the panels.
     */
    std::string drawProfileSvg(const Trajectory &trace, const ProfileLimits &limits, const std::string &title);
} // namespace lastmile::viz
