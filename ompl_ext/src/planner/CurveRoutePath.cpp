#include "lastmile/ompl_ext/planner/CurveRoutePath.h"

namespace lastmile
{
    CurveRoutePath::CurveRoutePath(const ompl::base::SpaceInformationPtr &si,
                                   const std::vector<const ompl::base::State *> &states, double arcLength)
        : PathGeometric(si), arcLength_(arcLength)
    {
        for (const ompl::base::State *s : states)
            append(s);
        original_ = reals();
    }

    double CurveRoutePath::length() const
    {
        return reals() == original_ ? arcLength_ : PathGeometric::length();
    }

    std::vector<double> CurveRoutePath::reals() const
    {
        std::vector<double> all, one;
        for (std::size_t i = 0; i < getStateCount(); ++i)
        {
            si_->getStateSpace()->copyToReals(one, getState(static_cast<unsigned int>(i)));
            all.insert(all.end(), one.begin(), one.end());
        }
        return all;
    }
} // namespace lastmile
