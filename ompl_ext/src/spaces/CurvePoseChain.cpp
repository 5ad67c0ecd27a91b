#include "lastmile/ompl_ext/spaces/CurvePoseChain.h"

#include <algorithm>
#include <cmath>

#include "lastmile/ompl_ext/spaces/CurveEndPoseCache.h"

namespace lastmile
{
    CurvePoseChain::CurvePoseChain(const Pose2 &start, const CubicCurvatureCurve &curve, bool reverse)
        : start_(start), startCos_(std::cos(start.theta)), startSin_(std::sin(start.theta)), reverse_(reverse),
          curve_(curve)
    {
        known_[0] = Known{0.0, Pose2{0.0, 0.0, 0.0}, 1.0, 0.0};
    }

    Pose2 CurvePoseChain::toWorld(const Pose2 &local) const
    {
        // compose(start, local) with the start's cosine and sine computed once; driven backwards, the
        // local pose is backwardsPose() of the curve's (x and theta mirrored).
        const double x = reverse_ ? -local.x : local.x, theta = reverse_ ? -local.theta : local.theta;
        return {start_.x + startCos_ * x - startSin_ * local.y, start_.y + startSin_ * x + startCos_ * local.y,
                normalizeAngle(start_.theta + theta)};
    }

    Pose2 CurvePoseChain::at(double s)
    {
        s = std::min(std::max(s, 0.0), curve_.length());
        // The last known pose at or before s (the first is at 0).
        const auto begin = known_.begin(), end = begin + static_cast<std::ptrdiff_t>(count_);
        const auto next = std::upper_bound(begin, end, s, [](double v, const Known &k) { return v < k.s; });
        const Known &base = *(next - 1);
        if (base.s == s)
            return toWorld(base.local);
        Known k;
        k.s = s;
        if (base.s == 0.0)
            k.local = s == curve_.length() ? cachedEndPose(curve_) : curve_.poseAt(s);
        else
        {
            const Pose2 step = curve_.subCurve(base.s, s).endPose();
            k.local = Pose2{base.local.x + base.cos * step.x - base.sin * step.y,
                            base.local.y + base.sin * step.x + base.cos * step.y, curve_.headingAt(s)};
        }
        k.cos = std::cos(k.local.theta);
        k.sin = std::sin(k.local.theta);
        const Pose2 pose = toWorld(k.local);
        if (count_ < CAPACITY)
        {
            std::move_backward(next, end, end + 1);
            *next = k;
            ++count_;
        }
        return pose;
    }
} // namespace lastmile
