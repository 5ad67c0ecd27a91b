#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"

using namespace lastmile;

TEST(CircleFootprint, RadiusFormulas)
{
    // Three circles: each covers an l/3 x w third, so R is half that third's diagonal.
    EXPECT_DOUBLE_EQ(CircleFootprint::circleRadius(4.0, 1.8), 0.5 * std::hypot(4.0 / 3.0, 1.8));
    EXPECT_DOUBLE_EQ(CircleFootprint::circleRadius(6.0, 2.2), std::sqrt((36.0 + 9.0 * 2.2 * 2.2) / 36.0));
    // One circle for squat shapes: half the diagonal of the whole rectangle.
    EXPECT_DOUBLE_EQ(CircleFootprint::circleRadius(0.5, 0.6), 0.5 * std::hypot(0.5, 0.6));
}

TEST(CircleFootprint, OneOrThreeCircles)
{
    EXPECT_EQ(CircleFootprint(4.0, 1.8).circleCount(), 3);
    EXPECT_EQ(CircleFootprint(1.3, 1.0).circleCount(), 3); // the threshold itself uses three
    EXPECT_EQ(CircleFootprint(1.29, 1.0).circleCount(), 1);
    EXPECT_EQ(CircleFootprint(0.5, 0.5).circleCount(), 1);
    const CircleFootprint car(4.0, 1.8);
    ASSERT_EQ(car.offsets().size(), 3u);
    EXPECT_DOUBLE_EQ(car.offsets()[0], -4.0 / 3.0);
    EXPECT_DOUBLE_EQ(car.offsets()[1], 0.0);
    EXPECT_DOUBLE_EQ(car.offsets()[2], 4.0 / 3.0);
    EXPECT_DOUBLE_EQ(car.boundingRadius(), 4.0 / 3.0 + car.radius());
}

// Oracle: the circles' x extent at a pose heading along x, from the circles themselves.
TEST(CircleFootprint, CoveredLengthIsTheCirclesExtentAlongTheHeading)
{
    for (const auto &[l, w] : {std::pair{4.0, 1.8}, std::pair{6.0, 2.2}, std::pair{0.5, 0.6}})
    {
        const CircleFootprint footprint(l, w);
        double xmin = 0.0, xmax = 0.0;
        for (const Circle &c : footprint.circlesAt({0.0, 0.0, 0.0}))
        {
            xmin = std::min(xmin, c.centre.x() - c.radius);
            xmax = std::max(xmax, c.centre.x() + c.radius);
        }
        EXPECT_NEAR(footprint.coveredLength(), xmax - xmin, 1e-12) << l << " x " << w;
        EXPECT_GT(footprint.coveredLength(), l) << "the circles reach past the rectangle's ends";
    }
    EXPECT_NEAR(CircleFootprint(4.0, 1.8).coveredLength(), 2.0 * (4.0 / 3.0 + 0.5 * std::hypot(4.0 / 3.0, 1.8)), 1e-12);
}

TEST(CircleFootprint, BadSizesAreRejected)
{
    EXPECT_THROW(CircleFootprint(0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(CircleFootprint(4.0, -1.0), std::invalid_argument);
    EXPECT_THROW(CircleFootprint(std::nan(""), 1.0), std::invalid_argument);
    EXPECT_THROW(CircleFootprint(INFINITY, 1.0), std::invalid_argument);
}

TEST(CircleFootprint, CirclesCoverTheRectangleDensely)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> size(0.3, 8.0), pos(-20.0, 20.0), ang(-M_PI, M_PI);
    for (int c = 0; c < 60; ++c)
    {
        const double l = size(rng), w = size(rng);
        const CircleFootprint fp(l, w);
        const Pose2 pose{pos(rng), pos(rng), ang(rng)};
        const std::vector<Circle> circles = fp.circlesAt(pose);
        const double cs = std::cos(pose.theta), sn = std::sin(pose.theta);
        const int n = 60;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j)
            {
                const double u = -0.5 * l + l * i / n, v = -0.5 * w + w * j / n;
                const Eigen::Vector2d p(pose.x + cs * u - sn * v, pose.y + sn * u + cs * v);
                bool covered = false;
                for (const Circle &ci : circles)
                    covered = covered || (p - ci.centre).norm() <= ci.radius * (1.0 + 1e-12) + 1e-12;
                ASSERT_TRUE(covered) << "l=" << l << " w=" << w << " point (" << u << ", " << v << ")";
            }
        // Every rectangle corner is exactly on a circle: the covering is tight.
        for (const Eigen::Vector2d &corner : fp.rectangleCorners(pose))
        {
            double best = INFINITY;
            for (const Circle &ci : circles)
                best = std::min(best, std::abs((corner - ci.centre).norm() - ci.radius));
            ASSERT_LT(best, 1e-9);
        }
    }
}

TEST(CircleFootprint, RectangleCornersAreCounterClockwiseAndMatchGeometry)
{
    const CircleFootprint fp(4.0, 1.8);
    const Pose2 pose{3.0, -2.0, 0.7};
    const RectangleCorners c = fp.rectangleCorners(pose);
    const RectangleCorners g = orientedRectangle(pose, 4.0, 1.8);
    for (int i = 0; i < 4; ++i)
        EXPECT_LT((c[static_cast<std::size_t>(i)] - g[static_cast<std::size_t>(i)]).norm(), 1e-12);
    EXPECT_NEAR(polygonSignedArea2(c), 2.0 * 4.0 * 1.8, 1e-9); // positive: counter-clockwise
    EXPECT_NEAR((c[1] - c[0]).norm(), 4.0, 1e-12);
    EXPECT_NEAR((c[2] - c[1]).norm(), 1.8, 1e-12);
}

TEST(CircleFootprint, MaxAbsOffsetIsTheFarthestCircleCentre)
{
    const CircleFootprint car(4.0, 1.8); // three circles at -L/3, 0, L/3
    EXPECT_DOUBLE_EQ(car.maxAbsOffset(), 4.0 / 3.0);
    double brute = 0.0;
    for (double d : car.offsets())
        brute = std::max(brute, std::abs(d));
    EXPECT_EQ(car.maxAbsOffset(), brute);
    EXPECT_EQ(CircleFootprint(1.0, 1.0).maxAbsOffset(), 0.0); // one circle at the centre
}
