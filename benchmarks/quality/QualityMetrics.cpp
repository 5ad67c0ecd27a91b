#include "QualityMetrics.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "lastmile/core/Geometry2D.h"

namespace lastmile::bench
{
    int curvatureWiggles(const std::vector<PathSample> &samples, double threshold)
    {
        int wiggles = 0;
        int lastSign = 0;
        for (const PathSample &p : samples)
        {
            if (std::abs(p.kappa) <= threshold)
                continue;
            const int sign = p.kappa > 0.0 ? 1 : -1;
            if (lastSign != 0 && sign != lastSign)
                ++wiggles;
            lastSign = sign;
        }
        return wiggles;
    }

    double wigglesPer100m(const std::vector<PathSample> &samples, double threshold)
    {
        const double length = samples.empty() ? 0.0 : samples.back().s - samples.front().s;
        return length < 1e-3 ? 0.0 : 100.0 * curvatureWiggles(samples, threshold) / length;
    }

    int curvatureJumps(const std::vector<PathSample> &samples, double threshold)
    {
        int jumps = 0;
        for (std::size_t i = 1; i < samples.size(); ++i)
            if (std::abs(samples[i].kappa - samples[i - 1].kappa) > threshold)
                ++jumps;
        return jumps;
    }

    double maxCurvatureRate(const std::vector<PathSample> &samples)
    {
        double rate = 0.0;
        for (std::size_t i = 1; i < samples.size(); ++i)
        {
            const double dk = std::abs(samples[i].kappa - samples[i - 1].kappa);
            const double ds = samples[i].s - samples[i - 1].s;
            if (dk == 0.0)
                continue;
            if (!(ds > 0.0))
                return std::numeric_limits<double>::infinity();
            rate = std::max(rate, dk / ds);
        }
        return rate;
    }

    std::string firstFootprintViolation(const Scenario &sc, const std::vector<PathSample> &samples)
    {
        if (samples.empty())
            return "empty path";
        const VehicleParams &v = sc.vehicle;
        std::ostringstream why;
        for (std::size_t i = 0; i < samples.size(); ++i)
        {
            const PathSample &p = samples[i];
            const RectangleCorners car = orientedRectangle(p.pose, v.length, v.width);
            if (i > 0 && (std::hypot(p.pose.x - samples[i - 1].pose.x, p.pose.y - samples[i - 1].pose.y) >
                              DENSE_CHECK_SPACING + 1e-9 ||
                          p.s - samples[i - 1].s > DENSE_CHECK_SPACING + 1e-9))
                why << "samples more than " << DENSE_CHECK_SPACING << " m apart at s = " << p.s;
            else if (!rectangleInsideBounds(car, sc.bounds))
                why << "out of bounds at s = " << p.s;
            else if (rectangleHitsStaticObstacle(car, sc))
                why << "rectangle collision at s = " << p.s;
            if (!why.str().empty())
                return why.str();
        }
        const Pose2 &first = samples.front().pose;
        if (std::hypot(first.x - sc.start.pose.x, first.y - sc.start.pose.y) > 1e-6 ||
            std::abs(angleDifference(first.theta, sc.start.pose.theta)) > 1e-6)
            return "does not start at the start";
        const Pose2 &end = samples.back().pose;
        if (std::hypot(end.x - sc.goal.pose.x, end.y - sc.goal.pose.y) > sc.goal.positionTolerance + 1e-9 ||
            std::abs(angleDifference(end.theta, sc.goal.pose.theta)) > sc.goal.headingTolerance + 1e-9)
            return "does not end in the goal region";
        return "";
    }
} // namespace lastmile::bench
