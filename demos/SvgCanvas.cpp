#include "SvgCanvas.h"

#include <cstdio>
#include <stdexcept>

namespace lastmile::viz
{
    namespace
    {
        std::string num(double v)
        {
            char buf[32];
            std::snprintf(buf, sizeof(buf), "%.2f", v);
            return buf;
        }
    } // namespace

    SvgCanvas::SvgCanvas(double xmin, double ymin, double xmax, double ymax, double pixelWidth)
        : xmin_(xmin), ymax_(ymax), width_(pixelWidth)
    {
        if (!(xmax > xmin) || !(ymax > ymin) || !(pixelWidth > 0.0))
            throw std::invalid_argument("SvgCanvas: empty world box");
        scale_ = pixelWidth / (xmax - xmin);
        height_ = (ymax - ymin) * scale_;
    }

    double SvgCanvas::px(double x) const
    {
        return (x - xmin_) * scale_;
    }
    double SvgCanvas::py(double y) const
    {
        return (ymax_ - y) * scale_;
    }

    std::string SvgCanvas::points(const std::vector<Eigen::Vector2d> &pts) const
    {
        std::string s;
        for (const auto &p : pts)
            s += num(px(p.x())) + "," + num(py(p.y())) + " ";
        return s;
    }

    void SvgCanvas::polyline(const std::vector<Eigen::Vector2d> &pts, const std::string &style)
    {
        body_ += "<polyline points='" + points(pts) + "' fill='none' " + style + "/>\n";
    }

    void SvgCanvas::polygon(const std::vector<Eigen::Vector2d> &pts, const std::string &style)
    {
        body_ += "<polygon points='" + points(pts) + "' " + style + "/>\n";
    }

    void SvgCanvas::circle(const Eigen::Vector2d &c, double r, const std::string &style)
    {
        body_ += "<circle cx='" + num(px(c.x())) + "' cy='" + num(py(c.y())) + "' r='" + num(r * scale_) + "' " +
                 style + "/>\n";
    }

    void SvgCanvas::line(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const std::string &style)
    {
        body_ += "<line x1='" + num(px(a.x())) + "' y1='" + num(py(a.y())) + "' x2='" + num(px(b.x())) + "' y2='" +
                 num(py(b.y())) + "' " + style + "/>\n";
    }

    void SvgCanvas::rect(double xmin, double ymin, double xmax, double ymax, const std::string &style)
    {
        body_ += "<rect x='" + num(px(xmin)) + "' y='" + num(py(ymax)) + "' width='" + num((xmax - xmin) * scale_) +
                 "' height='" + num((ymax - ymin) * scale_) + "' " + style + "/>\n";
    }

    void SvgCanvas::text(const Eigen::Vector2d &at, const std::string &content, double sizePx, const std::string &style)
    {
        body_ += "<text x='" + num(px(at.x())) + "' y='" + num(py(at.y())) + "' font-family='sans-serif' font-size='" +
                 num(sizePx) + "' " + style + ">" + escapeXml(content) + "</text>\n";
    }

    void SvgCanvas::raw(const std::string &markup)
    {
        body_ += markup + "\n";
    }

    std::string SvgCanvas::str() const
    {
        return "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='" + num(width_) +
               "' height='" + num(height_) + "' viewBox='0 0 " + num(width_) + " " + num(height_) +
               "'>\n<rect width='100%' height='100%' fill='white'/>\n" + body_ + "</svg>\n";
    }

    std::string escapeXml(const std::string &text)
    {
        std::string out;
        for (char c : text)
        {
            switch (c)
            {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '\'':
                out += "&apos;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
            }
        }
        return out;
    }
} // namespace lastmile::viz
