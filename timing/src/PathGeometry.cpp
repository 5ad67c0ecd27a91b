#include "lastmile/timing/PathGeometry.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "LinearPathNode.h"

namespace lastmile::timing
{
    PathNode detail::linearPathNode(const GeometricPath &p, double s, std::size_t segment)
    {
        if (p.empty())
            return {};
        if (s <= p.front().s)
            return p.front();
        if (s >= p.back().s)
            return p.back();
        // The first node beyond s: segment + 1 when s lies in [s_segment, s_{segment+1}) (s strictly increases).
        const auto next =
            segment + 1 < p.size() && p[segment].s <= s && s < p[segment + 1].s
                ? p.begin() + static_cast<std::ptrdiff_t>(segment + 1)
                : std::upper_bound(p.begin(), p.end(), s, [](double v, const PathNode &n) { return v < n.s; });
        const PathNode &b = *next;
        const PathNode &a = *(next - 1);
        const double u = (s - a.s) / (b.s - a.s);
        PathNode out;
        out.pose = {a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                    normalizeAngle(a.pose.theta + u * angleDifference(b.pose.theta, a.pose.theta))};
        out.kappa = a.kappa + u * (b.kappa - a.kappa);
        out.s = s;
        return out;
    }

    PathGeometry linearPathGeometry(const GeometricPath &path)
    {
        auto nodes = std::make_shared<const GeometricPath>(path);
        return [nodes](double s) { return detail::linearPathNode(*nodes, s); };
    }

    std::string validatePath(const GeometricPath &path)
    {
        if (path.empty())
            return "empty path";
        if (path.size() < 2)
            return "path has a single node: nothing to time";
        for (std::size_t i = 0; i < path.size(); ++i)
        {
            const PathNode &n = path[i];
            if (!isFinite(n.pose) || !std::isfinite(n.kappa) || !std::isfinite(n.s))
                return "node " + std::to_string(i) + " has a non-finite pose, curvature or arc length";
            if (i > 0 && !(n.s - path[i - 1].s > 1e-9))
                return "zero-length or backward segment between nodes " + std::to_string(i - 1) + " and " +
                       std::to_string(i) + " (s must strictly increase)";
        }
        return {};
    }
} // namespace lastmile::timing
