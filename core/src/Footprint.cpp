#include "lastmile/core/Footprint.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/core/Geometry2D.h"

namespace lastmile
{
    CircleFootprint::CircleFootprint(double length, double width)
        : length_(length), width_(width), radius_(circleRadius(length, width))
    {
        if (length / width < THREE_CIRCLE_ASPECT)
            offsets_ = {0.0};
        else
            offsets_ = {-length / 3.0, 0.0, length / 3.0};
    }

    double CircleFootprint::circleRadius(double length, double width)
    {
        if (!(length > 0.0) || !(width > 0.0) || !std::isfinite(length) || !std::isfinite(width))
            throw std::invalid_argument("footprint length and width must be positive and finite");
        if (length / width < THREE_CIRCLE_ASPECT)
            return std::sqrt((length * length + width * width) / 4.0);
        return std::sqrt((length * length + 9.0 * width * width) / 36.0);
    }

    Circle CircleFootprint::circleAt(const Pose2 &pose, int i) const
    {
        const double d = offsets_[static_cast<std::size_t>(i)];
        return {Eigen::Vector2d(pose.x + d * std::cos(pose.theta), pose.y + d * std::sin(pose.theta)), radius_};
    }

    double CircleFootprint::maxAbsOffset() const
    {
        double m = 0.0;
        for (double d : offsets_)
            m = std::max(m, std::abs(d));
        return m;
    }

    std::vector<Circle> CircleFootprint::circlesAt(const Pose2 &pose) const
    {
        std::vector<Circle> circles;
        circles.reserve(offsets_.size());
        for (int i = 0; i < circleCount(); ++i)
            circles.push_back(circleAt(pose, i));
        return circles;
    }

    double CircleFootprint::boundingRadius() const
    {
        return std::abs(offsets_.back()) + radius_;
    }

    std::array<Eigen::Vector2d, 4> CircleFootprint::rectangleCorners(const Pose2 &pose) const
    {
        return orientedRectangle(pose, length_, width_);
    }
} // namespace lastmile
