#include "PlotPanel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lastmile::viz
{
    Eigen::Vector2d PlotPanel::at(double t, double y) const
    {
        return {left + w * (t - t0) / (t1 - t0), bottom + h * (std::clamp(y, y0, y1) - y0) / (y1 - y0)};
    }

    std::string formatNumber(const char *fmt, double value)
    {
        char buf[64];
        std::snprintf(buf, sizeof(buf), fmt, value);
        return buf;
    }

    void drawPanelFrame(SvgCanvas &c, const PlotPanel &p, const std::string &title, const std::string &yLabel)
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
            c.text(a + Eigen::Vector2d(-1.2, -2.8), formatNumber("%.1f", t), 10.0);
        }
    }

    void drawValueTicks(SvgCanvas &c, const PlotPanel &p, const std::vector<double> &values)
    {
        for (double y : values)
        {
            const Eigen::Vector2d a = p.at(p.t0, y);
            c.text(a + Eigen::Vector2d(-5.0, -0.4), formatNumber("%.2g", y), 10.0);
        }
    }

    ProfileLimits profileLimits(const VehicleParams &vehicle)
    {
        return {vehicle.maxSpeed, vehicle.maxAccel, vehicle.maxReverseSpeed};
    }

    SpeedAccelPanels speedAccelPanels(double t0, double t1, const ProfileLimits &limits, double left, double bottom,
                                      double width, double profileH)
    {
        const double vTop = 1.1 * limits.maxSpeed, vBottom = -1.1 * limits.maxReverseSpeed;
        const double aTop = 1.2 * limits.maxAccel;
        return {PlotPanel{t0, t1, vBottom, vTop, left, bottom + profileH + 8.0, width, profileH - 4.0},
                PlotPanel{t0, t1, -aTop, aTop, left, bottom, width, profileH - 4.0}};
    }

    SpeedAccelPanels drawSpeedAccelPanels(SvgCanvas &c, const Trajectory &samples, double t0, double t1,
                                          const ProfileLimits &limits, double left, double bottom, double width,
                                          double profileH, const std::string &speedStyle, const std::string &accelStyle)
    {
        const SpeedAccelPanels panels = speedAccelPanels(t0, t1, limits, left, bottom, width, profileH);
        const PlotPanel &speed = panels.speed, &accel = panels.accel;
        const bool reverses = limits.maxReverseSpeed > 0.0;
        drawPanelFrame(c, speed,
                       reverses ? "Speed (m/s, negative: reversing), limits dashed" : "Speed (m/s), limit dashed", "v");
        drawPanelFrame(c, accel, "Acceleration (m/s^2), limits dashed", "a");
        const std::string dashed = "stroke='#c9302c' stroke-width='1.2' stroke-dasharray='6,4'";
        const std::string zeroLine = "stroke='#bbb' stroke-width='0.8'";
        const double maxAccel = limits.maxAccel;
        c.line(speed.at(t0, limits.maxSpeed), speed.at(t1, limits.maxSpeed), dashed);
        if (reverses)
        {
            c.line(speed.at(t0, -limits.maxReverseSpeed), speed.at(t1, -limits.maxReverseSpeed), dashed);
            c.line(speed.at(t0, 0.0), speed.at(t1, 0.0), zeroLine);
            drawValueTicks(c, speed, {-limits.maxReverseSpeed, 0.0, limits.maxSpeed});
        }
        else
            drawValueTicks(c, speed, {0.0, limits.maxSpeed});
        c.line(accel.at(t0, maxAccel), accel.at(t1, maxAccel), dashed);
        c.line(accel.at(t0, -maxAccel), accel.at(t1, -maxAccel), dashed);
        c.line(accel.at(t0, 0.0), accel.at(t1, 0.0), zeroLine);
        drawValueTicks(c, accel, {-maxAccel, maxAccel});
        if (!samples.empty())
        {
            std::vector<Eigen::Vector2d> vs, as;
            for (const TrajectorySample &r : samples)
            {
                vs.push_back(speed.at(r.t, r.v));
                as.push_back(accel.at(r.t, r.a));
            }
            c.polyline(vs, speedStyle);
            c.polyline(as, accelStyle);
        }
        return panels;
    }

    std::vector<double> niceTicks(double lo, double hi, int count)
    {
        if (!(hi > lo) || count < 1)
            return {lo};
        const double raw = (hi - lo) / count, mag = std::pow(10.0, std::floor(std::log10(raw)));
        double step = mag;
        for (double m : {1.0, 2.0, 5.0, 10.0})
            if (m * mag >= raw)
            {
                step = m * mag;
                break;
            }
        // Ticks by index: a step below the values' floating-point resolution (a range of a few ulps)
        // would never move v on.
        const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
        if (!(last - first <= 4.0 * count) || (first + 1.0) * step == first * step)
            return {lo};
        std::vector<double> ticks;
        for (double k = first; k <= last; k += 1.0)
        {
            const double v = k * step;
            ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
        }
        return ticks;
    }
} // namespace lastmile::viz
