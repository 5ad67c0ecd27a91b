#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <typeinfo>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurvePoseChain.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        const CurvatureStateSpace *curvatureSpaceOf(const ob::SpaceInformationPtr &si)
        {
            const auto *space = si ? dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()) : nullptr;
            if (!space)
                throw std::invalid_argument("CurveMotionValidator: the space information must use a "
                                            "CurvatureStateSpace");
            return space;
        }

        /**
         * A bound on |kappa| along \e curve a hair above its exact maximum, so that the world's precondition
         * check (the curvature bound it is given holds) never trips on rounding.
         */
        double curvatureBound(const CubicCurvatureCurve &curve)
        {
            return curve.maxAbsCurvature() * (1.0 + 1e-9) + 1e-12;
        }
    } // namespace

    CurveMotionValidator::CurveMotionValidator(const ob::SpaceInformationPtr &si,
                                               std::shared_ptr<const CollisionWorld> world, double margin)
        : ob::MotionValidator(si), space_(curvatureSpaceOf(si)), world_(std::move(world)), margin_(margin)
    {
        if (!std::isfinite(margin) || !(margin > 0.0))
            throw std::invalid_argument("CurveMotionValidator: margin must be a positive number");
    }

    void CurveMotionValidator::setFallbackSpacing(double spacing)
    {
        if (!std::isfinite(spacing) || !(spacing > 0.0))
            throw std::invalid_argument("CurveMotionValidator: fallback spacing must be a positive number");
        fallbackSpacing_ = spacing;
    }

    const CollisionWorld *CurveMotionValidator::world() const
    {
        if (world_)
            return world_.get();
        // Looked up at check time: the checker may be set after this validator.
        const auto *checker = dynamic_cast<const FootprintValidityChecker *>(si_->getStateValidityChecker().get());
        return checker ? &checker->world() : nullptr;
    }

    bool CurveMotionValidator::withinLimits(const CubicCurvatureCurve &curve) const
    {
        return curveWithinLimits(curve, space_->vehicle());
    }

    bool CurveMotionValidator::checkerAddsRules() const
    {
        // The world's motion check proves exactly what a plain FootprintValidityChecker on the same world
        // accepts. Any other checker (a subclass with rules of its own, another world, a user's class)
        // is asked for the sampled states too, so that si->isValid() holds along every accepted motion.
        const ob::StateValidityChecker *checker = si_->getStateValidityChecker().get();
        if (!checker || typeid(*checker) == typeid(ob::AllValidStateValidityChecker))
            return false;
        const auto *footprint = dynamic_cast<const FootprintValidityChecker *>(checker);
        return !(footprint && typeid(*checker) == typeid(FootprintValidityChecker) && &footprint->world() == world());
    }

    bool CurveMotionValidator::collisionFree(const PathNode &start, const CubicCurvatureCurve &curve) const
    {
        if (const CollisionWorld *w = world())
        {
            CurvePoseChain poses(start.pose, curve, start.reverse);
            const auto poseAt = [&](double s) { return poses.at(s); };
            if (!w->isMotionValid(poseAt, curve.length(), curvatureBound(curve), margin_))
                return false;
            if (!checkerAddsRules())
                return true;
        }
        return firstInvalid(start, curve) < 0.0;
    }

    double CurveMotionValidator::firstInvalid(const PathNode &start, const CubicCurvatureCurve &curve) const
    {
        const CollisionWorld *w = world();
        const bool askChecker = !w || checkerAddsRules();
        double spacing = fallbackSpacing_;
        if (w)
        {
            const double proven = w->motionCheckSpacing(margin_, curvatureBound(curve));
            spacing = askChecker ? std::min(spacing, proven) : proven;
        }
        const int n = std::max(1, static_cast<int>(std::ceil(curve.length() / spacing)));
        ob::State *state = si_->allocState();
        double bad = -1.0;
        for (int i = 0; i <= n && bad < 0.0; ++i)
        {
            const double s = curve.length() * i / n;
            const PathNode node = advanceAlongCurve(start, curve, s);
            bool ok = !w || w->isValid(node.pose, margin_);
            if (ok && askChecker)
            {
                CurvatureStateSpace::fromNode(node, state);
                ok = si_->isValid(state);
            }
            if (!ok)
                bad = s;
        }
        si_->freeState(state);
        return bad;
    }

    bool CurveMotionValidator::checkCurve(const PathNode &start, const CubicCurvatureCurve &curve) const
    {
        if (!withinLimits(curve))
            return false;
        ob::State *end = si_->allocState();
        PathNode last = curveEnd(start, curve);
        // withinLimits() has checked the curvature (with its slack): bounds here are about the position.
        const double kmax = space_->vehicle().maxCurvature;
        last.kappa = std::clamp(last.kappa, -kmax, kmax);
        CurvatureStateSpace::fromNode(last, end);
        const bool inBounds = si_->satisfiesBounds(end);
        si_->freeState(end);
        return inBounds && collisionFree(start, curve);
    }

    bool CurveMotionValidator::checkEdge(const PathNode &start, const CubicCurvatureCurve &curve) const
    {
        // Counted like checkMotion(), so OMPL's benchmark statistics (valid segment fraction) see the planner's checks.
        const bool ok = checkCurve(start, curve);
        if (ok)
            ++valid_;
        else
            ++invalid_;
        return ok;
    }

    bool CurveMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
    {
        PathNode start = CurvatureStateSpace::toNode(s1);
        const CurveSolverResult res = space_->connectEitherWay(start, CurvatureStateSpace::toNode(s2), start.reverse);
        const bool ok = res.converged() && si_->isValid(s2) && checkCurve(start, res.curve);
        if (ok)
            ++valid_;
        else
            ++invalid_;
        return ok;
    }

    bool CurveMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                           std::pair<ob::State *, double> &lastValid) const
    {
        PathNode start = CurvatureStateSpace::toNode(s1);
        const CurveSolverResult res = space_->connectEitherWay(start, CurvatureStateSpace::toNode(s2), start.reverse);
        if (!res.converged() || !withinLimits(res.curve))
        {
            if (lastValid.first)
                si_->copyState(lastValid.first, s1);
            lastValid.second = 0.0;
            ++invalid_;
            return false;
        }
        if (checkCurve(start, res.curve) && si_->isValid(s2))
        {
            ++valid_;
            return true;
        }
        // Find the first invalid sample and report the sample before it.
        const double spacingLength = res.curve.length();
        double bad = firstInvalid(start, res.curve);
        if (bad < 0.0)
            bad = spacingLength; // only the end (bounds or the checker) failed
        const CollisionWorld *w = world();
        const double spacing = w ? w->motionCheckSpacing(margin_, curvatureBound(res.curve)) : fallbackSpacing_;
        const double good = std::max(0.0, bad - spacing);
        if (lastValid.first)
            CurvatureStateSpace::fromNode(advanceAlongCurve(start, res.curve, good), lastValid.first);
        lastValid.second = good / spacingLength;
        ++invalid_;
        return false;
    }

    std::shared_ptr<CurveMotionValidator> curveMotionValidatorFor(const ompl::base::SpaceInformationPtr &si,
                                                                  ompl::base::MotionValidatorPtr &userValidator)
    {
        auto curves = std::dynamic_pointer_cast<CurveMotionValidator>(si->getMotionValidator());
        userValidator = curves ? nullptr : si->getMotionValidator();
        return curves ? curves : std::make_shared<CurveMotionValidator>(si);
    }
} // namespace lastmile
