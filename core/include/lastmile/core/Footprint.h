#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    /** \brief A circle in the plane. */
    struct Circle
    {
        Eigen::Vector2d centre{Eigen::Vector2d::Zero()};
        double radius{0.0};
    };

    /**
     * \brief The paper's covering-circle model of a rectangle of length l (along the heading) and
     * width w, centred on the pose.
     *
     * For l/w >= 1.3 three circles of radius sqrt((l^2 + 9 w^2)/36) sit at -l/3, 0, +l/3 along the
     * heading (each covers an l/3 x w third of the rectangle); for squat shapes (a pedestrian) one
     * circle of radius sqrt((l^2 + w^2)/4) covers the whole rectangle. Either way the circles cover
     * the rectangle, so a circle-free pose is a rectangle-free pose.
     */
    class CircleFootprint
    {
    public:
        /** \brief Aspect ratio l/w from which three circles are used instead of one. */
        static constexpr double THREE_CIRCLE_ASPECT = 1.3;

        CircleFootprint(double length, double width);

        /** \brief The paper's radius formula for a rectangle of length \e l and width \e w. */
        static double circleRadius(double length, double width);

        double length() const { return length_; }
        double width() const { return width_; }
        double radius() const { return radius_; }

        /** \brief Number of circles: 3, or 1 for shapes with l/w < 1.3. */
        int circleCount() const { return static_cast<int>(offsets_.size()); }

        /** \brief Offsets of the circle centres along the heading, m. */
        const std::vector<double> &offsets() const { return offsets_; }
        /** \brief The largest |offset|: how far a circle centre lies from the pose centre, m. */
        double maxAbsOffset() const;

        /** \brief The covering circles at \e pose. */
        std::vector<Circle> circlesAt(const Pose2 &pose) const;

        /** \brief Circle i at \e pose. */
        Circle circleAt(const Pose2 &pose, int i) const;

        /** \brief Radius of the smallest circle about the pose centre that contains all circles. */
        double boundingRadius() const;

        /**
         * \brief The circles' extent along the heading, 2 boundingRadius(): the car's length as collision
         * checking sees it (4.9 m for the shipped 4 m x 1.8 m car), m.
         */
        double coveredLength() const { return 2.0 * boundingRadius(); }

        /** \brief The four corners of the exact rectangle at \e pose, counter-clockwise. */
        std::array<Eigen::Vector2d, 4> rectangleCorners(const Pose2 &pose) const;

    private:
        double length_;
        double width_;
        double radius_;
        std::vector<double> offsets_;
    };
} // namespace lastmile
