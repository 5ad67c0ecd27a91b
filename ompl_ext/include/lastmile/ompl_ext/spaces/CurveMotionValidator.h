#pragma once

#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>

#include "lastmile/core/PathNode.h"
#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/curves/CubicCurvatureCurve.h"

namespace lastmile
{
    class CurvatureStateSpace;

    /**
     * \brief Motion validity for a CurvatureStateSpace: the motion from s1 to s2 is the connecting
     * cubic-curvature curve (the same one interpolate() follows). It is valid when the curve exists
     * (the solver converged), respects |kappa| <= kmax and |dkappa/ds| <= the rate limit over its
     * whole length, and is collision free.
     *
     * Collision checking: with a CollisionWorld (given here, or taken from the SpaceInformation's
     * FootprintValidityChecker at check time) the curve is checked with
     * CollisionWorld::isMotionValid() (adaptive samples, each free at least at \e margin, covering the
     * curve for its own max |kappa|), so a valid answer is a proof (at the price of rejecting some
     * motions closer than \e margin to an obstacle). Without one, states are checked with the SpaceInformation's
     * validity checker every fallbackSpacing() metres (a resolution, not a proof). When the SpaceInformation's checker
     * is not a plain FootprintValidityChecker on the same world (a subclass adding rules, a user's checker), the
     * world's proof is kept and every sample (at the finer of the two spacings) must also pass
     * si->isValid(), so a motion accepted here never holds a state the user's checker rejects at those samples.
     *
     * Errors: the constructor and setFallbackSpacing() throw std::invalid_argument for a bad argument; the
     * checks never throw: a motion that cannot be checked (no curve, out of bounds) is invalid.
     */
    class CurveMotionValidator : public ompl::base::MotionValidator
    {
    public:
        /** \brief Spacing of the fallback state checks (no CollisionWorld), m. */
        static constexpr double DEFAULT_FALLBACK_SPACING = 0.05;

        /** \throws std::invalid_argument when \e si's space is not a CurvatureStateSpace or margin <= 0 */
        explicit CurveMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                      std::shared_ptr<const CollisionWorld> world = nullptr,
                                      double margin = CollisionWorld::DEFAULT_MOTION_MARGIN);

        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /**
         * \brief As checkMotion(s1, s2); on failure \e lastValid gets the last valid state along the curve
         * (found at the check spacing) and its fraction of the curve's length. When no curve exists the
         * last valid state is s1 at fraction 0.
         */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;

        /** \brief True when \e curve respects the vehicle's curvature and curvature-rate limits everywhere. */
        bool withinLimits(const CubicCurvatureCurve &curve) const;

        /**
         * \brief Collision check (and limits) of \e curve driven from \e start; also requires the end state
         * to satisfy the space's bounds. This is what the planner calls for its edges.
         */
        bool checkCurve(const PathNode &start, const CubicCurvatureCurve &curve) const;
        /** \brief checkCurve(), counted in getValidMotionCount() / getInvalidMotionCount() as checkMotion() is. */
        bool checkEdge(const PathNode &start, const CubicCurvatureCurve &curve) const;
        /**
         * \brief True when the SpaceInformation's validity checker may reject states the world accepts
         * (anything but a plain FootprintValidityChecker on world(), or OMPL's all-valid checker): then
         * every sample along a motion is also passed to si->isValid().
         */
        bool checkerAddsRules() const;

        /** \brief The world used for checks, or nullptr (then the fallback is used). */
        const CollisionWorld *world() const;
        double margin() const { return margin_; }
        double fallbackSpacing() const { return fallbackSpacing_; }
        /** \throws std::invalid_argument unless positive and finite */
        void setFallbackSpacing(double spacing);

    private:
        /** \brief Arc length of the first invalid sample of \e curve, or a negative number when all are valid. */
        double firstInvalid(const PathNode &start, const CubicCurvatureCurve &curve) const;
        bool collisionFree(const PathNode &start, const CubicCurvatureCurve &curve) const;

        const CurvatureStateSpace *space_;
        std::shared_ptr<const CollisionWorld> world_;
        double margin_;
        double fallbackSpacing_{DEFAULT_FALLBACK_SPACING};
    };

    /**
     * \brief The validator that lastmile's planning code checks curves with: the SpaceInformation's when
     * it is a CurveMotionValidator (\e userValidator is then null), else a new one on \e si, and the
     * application's own motion validator in \e userValidator, to be asked for every edge too so that the
     * path passes PathGeometric::check() with it (CurveBiRRT, CurvePathShortcutter).
     */
    std::shared_ptr<CurveMotionValidator> curveMotionValidatorFor(const ompl::base::SpaceInformationPtr &si,
                                                                  ompl::base::MotionValidatorPtr &userValidator);
} // namespace lastmile
