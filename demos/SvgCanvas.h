#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace lastmile::viz
{
    /**
     * \brief A small SVG writer in world coordinates (y up), shared by every picture lastmile draws.
     *
     * The canvas maps the world box [xmin, xmax] x [ymin, ymax] to an image \e pixelWidth wide.
     * Styles are plain SVG attribute strings, e.g. "fill='none' stroke='#333' stroke-width='2'".
     */
    class SvgCanvas
    {
    public:
        SvgCanvas(double xmin, double ymin, double xmax, double ymax, double pixelWidth = 900.0);

        void polyline(const std::vector<Eigen::Vector2d> &points, const std::string &style);
        void polygon(const std::vector<Eigen::Vector2d> &points, const std::string &style);
        void circle(const Eigen::Vector2d &centre, double radius, const std::string &style);
        void line(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const std::string &style);
        void rect(double xmin, double ymin, double xmax, double ymax, const std::string &style);
        /** \brief Text at a world position, size in pixels. */
        void text(const Eigen::Vector2d &at, const std::string &content, double sizePx = 12.0,
                  const std::string &style = "fill='#222'");
        /** \brief Raw SVG markup in pixel coordinates (legends, titles). */
        void raw(const std::string &markup);

        double pixelWidth() const { return width_; }
        double pixelHeight() const { return height_; }
        /** \brief World length to pixels. */
        double scale() const { return scale_; }

        /** \brief The pixel coordinates of world x and world y (y grows downwards in pixels). */
        double px(double x) const;
        double py(double y) const;

        /** \brief The finished document. */
        std::string str() const;

    private:
        std::string points(const std::vector<Eigen::Vector2d> &pts) const;

        double xmin_, ymax_, scale_, width_, height_;
        std::string body_;
    };

    /** \brief XML-escape text for SVG. */
    std::string escapeXml(const std::string &text);
} // namespace lastmile::viz
