#include "lastmile/ompl_ext/planner/CurvePathValidation.h"

#include <ompl/base/ScopedState.h>
#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

namespace ob = ompl::base;

namespace lastmile
{
    const CurvatureStateSpace *requireCurvatureSpace(const ob::SpaceInformationPtr &si, const std::string &user)
    {
        const auto *space = dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get());
        if (!space)
            throw ompl::Exception(user, "needs a lastmile::CurvatureStateSpace");
        return space;
    }

    CurvePathValidation::CurvePathValidation(const ob::SpaceInformationPtr &si) : si_(si)
    {
        requireCurvatureSpace(si_, "CurvePathValidation");
        // As CurveBiRRT: the curve checks first, then the application's validator on every piece.
        curveValidator_ = curveMotionValidatorFor(si_, userMotionValidator_);
    }

    bool CurvePathValidation::curveValid(const PathNode &from, const CubicCurvatureCurve &curve) const
    {
        return curveValidator_->checkCurve(from, curve);
    }

    bool CurvePathValidation::piecesValid(const std::vector<CurveSegment> &pieces, const PathNode &to) const
    {
        ob::ScopedState<> a(si_), b(si_);
        for (std::size_t k = 0; k < pieces.size(); ++k)
        {
            CurvatureStateSpace::fromNode(pieces[k].start, a.get());
            CurvatureStateSpace::fromNode(k + 1 < pieces.size() ? pieces[k + 1].start : to, b.get());
            if ((k > 0 && !si_->isValid(a.get())) ||
                (userMotionValidator_ && !userMotionValidator_->checkMotion(a.get(), b.get())))
                return false;
        }
        return true;
    }

    bool CurvePathValidation::pathValid(const std::vector<CurveSegment> &path) const
    {
        if (path.empty())
            return false;
        for (const CurveSegment &seg : path)
            if (!curveValid(seg.start, seg.curve))
                return false;
        return piecesValid(path, path.back().end());
    }
} // namespace lastmile
