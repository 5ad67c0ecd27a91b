#include "PathMetrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lastmile::bench
{
    namespace
    {
        namespace ob = ompl::base;

        /** Exact pose after driving signed arc length \e ds with constant steering curvature \e kappa. */
        Pose2 advanceArc(const Pose2 &p, double kappa, double ds)
        {
            if (std::abs(kappa) < 1e-12)
                return {p.x + ds * std::cos(p.theta), p.y + ds * std::sin(p.theta), p.theta};
            const double theta = p.theta + kappa * ds;
            return {p.x + (std::sin(theta) - std::sin(p.theta)) / kappa,
                    p.y - (std::cos(theta) - std::cos(p.theta)) / kappa, normalizeAngle(theta)};
        }

        /** Walk one constant-curvature piece of signed length \e ds, appending samples (both ends included). */
        void walkPiece(Pose2 &pose, double kappa, double ds, double spacing, std::vector<PathSample> &out)
        {
            const int direction = ds < 0.0 ? -1 : 1;
            const int n = std::max(1, static_cast<int>(std::ceil(std::abs(ds) / spacing)));
            const Pose2 start = pose;
            const double s0 = out.empty() ? 0.0 : out.back().s;
            out.push_back({start, kappa, direction, s0});
            for (int k = 1; k <= n; ++k)
                out.push_back({advanceArc(start, kappa, ds * k / n), kappa, direction, s0 + std::abs(ds) * k / n});
            pose = out.back().pose;
        }

        Pose2 se2Pose(const ob::State *state)
        {
            const auto *s = state->as<ob::SE2StateSpace::StateType>();
            return {s->getX(), s->getY(), s->getYaw()};
        }

        void checkSpacing(double spacing)
        {
            if (!(spacing > 0.0) || !std::isfinite(spacing))
                throw std::invalid_argument("path sampling spacing must be a positive finite number");
        }
    } // namespace

    std::vector<PathSample> sampleCurvePath(const std::vector<CurveSegment> &segments, double spacing)
    {
        checkSpacing(spacing);
        std::vector<PathSample> out;
        for (const PathNode &n : sampleSegments(segments, spacing))
            out.push_back({n.pose, n.kappa, n.reverse ? -1 : 1, n.s});
        return out;
    }

    std::vector<PathSample> sampleDubinsPath(const ob::DubinsStateSpace &space, double turningRadius,
                                             const ompl::geometric::PathGeometric &path, double spacing)
    {
        checkSpacing(spacing);
        std::vector<PathSample> out;
        const double rho = turningRadius;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        {
            const ob::DubinsStateSpace::DubinsPath dp = space.dubins(path.getState(i), path.getState(i + 1));
            Pose2 pose = se2Pose(path.getState(i));
            for (int k = 0; k < 3; ++k)
            {
                const double ds = dp.length_[k] * rho;
                if (ds <= 0.0)
                    continue;
                const double kappa = dp.type_[k] == ob::DubinsStateSpace::DUBINS_LEFT    ? 1.0 / rho
                                     : dp.type_[k] == ob::DubinsStateSpace::DUBINS_RIGHT ? -1.0 / rho
                                                                                         : 0.0;
                walkPiece(pose, kappa, ds, spacing, out);
            }
        }
        return out;
    }

    std::vector<PathSample> sampleReedsSheppPath(const ob::ReedsSheppStateSpace &space, double turningRadius,
                                                 const ompl::geometric::PathGeometric &path, double spacing)
    {
        checkSpacing(spacing);
        std::vector<PathSample> out;
        const double rho = turningRadius;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        {
            const ob::ReedsSheppStateSpace::ReedsSheppPath rp =
                space.reedsShepp(path.getState(i), path.getState(i + 1));
            Pose2 pose = se2Pose(path.getState(i));
            for (int k = 0; k < 5; ++k)
            {
                const double ds = rp.length_[k] * rho;
                if (rp.type_[k] == ob::ReedsSheppStateSpace::RS_NOP || ds == 0.0)
                    continue;
                const double kappa = rp.type_[k] == ob::ReedsSheppStateSpace::RS_LEFT    ? 1.0 / rho
                                     : rp.type_[k] == ob::ReedsSheppStateSpace::RS_RIGHT ? -1.0 / rho
                                                                                         : 0.0;
                walkPiece(pose, kappa, ds, spacing, out);
            }
        }
        return out;
    }

    PathMetrics measurePath(const std::vector<PathSample> &samples, const CollisionWorld &world)
    {
        if (samples.empty())
            throw std::invalid_argument("measurePath: no samples");
        PathMetrics m;
        m.minClearance = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < samples.size(); ++i)
        {
            const PathSample &p = samples[i];
            m.maxCurvature = std::max(m.maxCurvature, std::abs(p.kappa));
            m.minClearance = std::min(m.minClearance, world.clearance(p.pose));
            if (i == 0)
                continue;
            const PathSample &q = samples[i - 1];
            m.maxCurvatureJump = std::max(m.maxCurvatureJump, std::abs(p.kappa - q.kappa));
            if (p.direction != q.direction)
                ++m.cusps;
        }
        m.length = samples.back().s - samples.front().s;
        return m;
    }
} // namespace lastmile::bench
