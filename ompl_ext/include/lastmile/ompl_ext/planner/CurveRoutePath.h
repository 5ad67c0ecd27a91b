#pragma once

#include <vector>

#include <ompl/geometric/PathGeometric.h>

namespace lastmile
{
    /**
     * \brief A PathGeometric of a planner's route that knows its arc length.
     *
     * PathGeometric::length() sums StateSpace::distance() over the path's edges, and the
     * CurvatureStateSpace's distance solves a curve boundary-value problem per edge (both ways when
     * the car may reverse): for a route whose curves the planner already has, that is most of the
     * cost of reporting a solution (ProblemDefinition::addSolutionPath() asks for the length). While
     * the path's states are the ones it was made with, length() returns the route's arc length;
     * once they are changed (interpolated, simplified, edited in place) it is PathGeometric::length().
     */
    class CurveRoutePath : public ompl::geometric::PathGeometric
    {
    public:
        /** \brief The path through copies of \e states, whose edges' curves are \e arcLength long in all. */
        CurveRoutePath(const ompl::base::SpaceInformationPtr &si, const std::vector<const ompl::base::State *> &states,
                       double arcLength);

        /** \brief The route's arc length while the states are unchanged, else PathGeometric::length(). */
        double length() const override;

    private:
        /** Every state's real values, one after the other. */
        std::vector<double> reals() const;

        std::vector<double> original_;
        double arcLength_;
    };
} // namespace lastmile
