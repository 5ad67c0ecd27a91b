#include "lastmile/ompl_ext/spaces/CurveEndPoseCache.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace lastmile
{
    namespace
    {
        using Key = std::array<std::uint64_t, 5>;

        Key keyOf(const CubicCurvatureCurve &curve)
        {
            const double values[5] = {curve.kappa0(), curve.a(), curve.b(), curve.c(), curve.length()};
            Key key;
            std::memcpy(key.data(), values, sizeof values);
            return key;
        }

        std::size_t slotOf(const Key &key)
        {
            std::uint64_t h = 0x9e3779b97f4a7c15ULL;
            for (std::uint64_t word : key)
            {
                h ^= word + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
                h *= 0xff51afd7ed558ccdULL;
            }
            return static_cast<std::size_t>((h ^ (h >> 29)) & (CURVE_END_POSE_CACHE_SLOTS - 1));
        }

        struct Slot
        {
            bool used{false};
            Key key{};
            Pose2 end;
        };
    } // namespace

    Pose2 cachedEndPose(const CubicCurvatureCurve &curve)
    {
        static_assert((CURVE_END_POSE_CACHE_SLOTS & (CURVE_END_POSE_CACHE_SLOTS - 1)) == 0, "a power of two");
        thread_local std::vector<Slot> slots(CURVE_END_POSE_CACHE_SLOTS);
        const Key key = keyOf(curve);
        Slot &slot = slots[slotOf(key)];
        if (!slot.used || slot.key != key)
            slot = Slot{true, key, curve.endPose()};
        return slot.end;
    }
} // namespace lastmile
