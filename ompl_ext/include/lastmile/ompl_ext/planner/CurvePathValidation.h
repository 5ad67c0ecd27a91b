#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    class CurvatureStateSpace;
    class CurveMotionValidator;

    /**
     * \brief \e si's state space as a CurvatureStateSpace.
     * \throws ompl::Exception naming \e user when it is another space
     */
    const CurvatureStateSpace *requireCurvatureSpace(const ompl::base::SpaceInformationPtr &si,
                                                     const std::string &user);

    /**
     * \brief The checks a curve must pass to become part of a lastmile path, as CurveBiRRT checks its
     * edges: the CurveMotionValidator along the curve (both limits over its whole length, collision
     * with the world's proof, the end in bounds), SpaceInformation::isValid() at every piece vertex
     * after the first, and the application's own motion validator (when the SpaceInformation's is not
     * a CurveMotionValidator) for every piece, so that the path passes PathGeometric::check() with it.
     * The one validation of the path post-processing (CurvePathShortcutter, CurvePathOptimizer).
     */
    class CurvePathValidation
    {
    public:
        /** \throws ompl::Exception when the space is not a CurvatureStateSpace */
        explicit CurvePathValidation(const ompl::base::SpaceInformationPtr &si);

        /** \brief The CurveMotionValidator's check of \e curve driven from \e from (limits, collision, bounds). */
        bool curveValid(const PathNode &from, const CubicCurvatureCurve &curve) const;

        /**
         * \brief The checks of consecutive \e pieces ending at \e to: isValid() at every piece start after
         * the first and the application's motion validator from each piece start to the next (the last to
         * \e to). The curves themselves are checked by curveValid().
         */
        bool piecesValid(const std::vector<CurveSegment> &pieces, const PathNode &to) const;

        /** \brief Every segment of \e path passes curveValid() and the path passes piecesValid() to its end. */
        bool pathValid(const std::vector<CurveSegment> &path) const;

        const std::shared_ptr<CurveMotionValidator> &curveValidator() const { return curveValidator_; }

    private:
        ompl::base::SpaceInformationPtr si_;
        std::shared_ptr<CurveMotionValidator> curveValidator_;
        /** The application's own motion validator (null when si's is a CurveMotionValidator). */
        ompl::base::MotionValidatorPtr userMotionValidator_;
    };
} // namespace lastmile
