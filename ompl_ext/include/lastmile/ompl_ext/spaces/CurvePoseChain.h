#pragma once

#include <array>
#include <cstddef>

#include "lastmile/core/Pose2.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    /**
     * \brief Poses along one curve from a start pose, for a motion check that asks for them in any order:
     * each is integrated from the nearest arc length at or before it already asked for, not from the
     * curve's start.
     *
     * at(s) is advanceAlongCurve(start, curve, s).pose up to rounding (start.reverse = \e reverse), and exactly that
     * when no pose between 0 and s has been asked for (the first poses of a bisection, the end among them): the heading
     * is the same exact polynomial, wrapped the same way; the position integrates only the stretch from the nearest
     * earlier pose, by the curve's own Gauss-Legendre rule on subCurve(). A motion check that bisects its curve
     * integrates about log2(samples) curve lengths in all, not samples / 2. Up to CAPACITY poses are remembered (no
     * allocation); later ones are integrated from the nearest remembered one.
     */
    class CurvePoseChain
    {
    public:
        /** \brief Poses remembered at most. */
        static constexpr std::size_t CAPACITY = 64;

        /** \brief Poses along \e curve started at \e start, driven backwards when \e reverse (as a
            CurveSegment whose start.reverse is set); \e curve must outlive this object. */
        CurvePoseChain(const Pose2 &start, const CubicCurvatureCurve &curve, bool reverse = false);

        /** \brief The pose \e s along the curve (s clamped to [0, length]), theta wrapped to (-pi, pi]. */
        Pose2 at(double s);

    private:
        /** A pose in the curve's start frame, with its heading's cosine and sine. */
        struct Known
        {
            double s;
            Pose2 local;
            double cos, sin;
        };

        Pose2 toWorld(const Pose2 &local) const;

        Pose2 start_;
        double startCos_, startSin_;
        bool reverse_;
        const CubicCurvatureCurve &curve_;
        std::array<Known, CAPACITY> known_; ///< the first count_, sorted by s, starting with s = 0
        std::size_t count_{1};
    };
} // namespace lastmile
