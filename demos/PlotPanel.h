#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "SvgCanvas.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/core/VehicleParams.h"

namespace lastmile::viz
{
    /**
     * \brief One panel of a figure: the data box [t0, t1] x [y0, y1] mapped to the rectangle
     * (left, bottom, w, h) in figure units (SvgCanvas world coordinates). Shared by every plot.
     */
    struct PlotPanel
    {
        double t0, t1, y0, y1;     ///< data range
        double left, bottom, w, h; ///< figure units

        /** \brief Figure position of data point (t, y); y is clamped to the panel. */
        Eigen::Vector2d at(double t, double y) const;
    };

    /** \brief printf-style formatting of one number. */
    std::string formatNumber(const char *fmt, double value);

    /** \brief Panel frame, bold title above it, y label left of it and six time ticks below it. */
    void drawPanelFrame(SvgCanvas &c, const PlotPanel &p, const std::string &title, const std::string &yLabel);

    /** \brief Value labels at the left edge of the panel. */
    void drawValueTicks(SvgCanvas &c, const PlotPanel &p, const std::vector<double> &values);

    /** \brief The limits a speed and acceleration figure shows. */
    struct ProfileLimits
    {
        double maxSpeed{0.0};        ///< m/s, driving forward
        double maxAccel{0.0};        ///< m/s^2
        double maxReverseSpeed{0.0}; ///< m/s, driving backwards; 0: forward only (the speed axis starts at 0)
    };

    /** \brief The vehicle's max_speed, max_accel and max_reverse_speed. */
    ProfileLimits profileLimits(const VehicleParams &vehicle);

    /** \brief The speed and acceleration panels drawn by drawSpeedAccelPanels(). */
    struct SpeedAccelPanels
    {
        PlotPanel speed, accel;
    };

    /**
     * \brief The two panels of speed and acceleration against time over [t0, t1] (signed speed from
     * -1.1 maxReverseSpeed, or 0, up to 1.1 maxSpeed; acceleration within +-1.2 maxAccel), each
     * \e profileH high and stacked upwards from \e bottom; the limits are dashed lines. \e samples
     * (may be empty) are drawn as one polyline per panel with the given styles.
     */
    SpeedAccelPanels speedAccelPanels(double t0, double t1, const ProfileLimits &limits, double left, double bottom,
                                      double width, double profileH);

    /** \brief Draws the panels of speedAccelPanels() and the curves of \e samples (see there). */
    SpeedAccelPanels drawSpeedAccelPanels(SvgCanvas &c, const Trajectory &samples, double t0, double t1,
                                          const ProfileLimits &limits, double left, double bottom, double width,
                                          double profileH,
                                          const std::string &speedStyle = "stroke='#1f5fbf' stroke-width='1.8'",
                                          const std::string &accelStyle = "stroke='#1f5fbf' stroke-width='1.8'");

    /** \brief About \e count round tick values (steps of 1, 2 or 5 times a power of ten) covering [lo, hi]. */
    std::vector<double> niceTicks(double lo, double hi, int count = 5);
} // namespace lastmile::viz
