#pragma once

#include <vector>

#include <Eigen/Core>
#include <ompl/util/RandomNumbers.h>

namespace lastmile
{
    /**
     * \brief Sample points around a route (a polyline, e.g. a FreeSpaceRoute's): a point drawn uniformly
     * by arc length along the route, moved by a Gaussian in the route's frame there, of standard deviation
     * \e sigmaAlong along the tangent and \e sigmaAcross across it. CurveBiRRT draws some of its samples
     * from it (CurveBiRRT::setGuideSampler()), so its trees grow along the route's homotopy class while
     * its other samples keep the search complete.
     *
     * Errors: std::invalid_argument for a route of fewer than two points or of zero length, or a standard
     * deviation that is not a positive number.
     */
    class RouteGuideSampler
    {
    public:
        /** \brief Default spread along the route, m (about a car length): samples lead the trees along it. */
        static constexpr double DEFAULT_SIGMA_ALONG = 4.0;
        /** \brief Default spread across the route, m (about a car width): the trees grow curves the car can drive
            near the route, not only against the corners it is pulled taut round. */
        static constexpr double DEFAULT_SIGMA_ACROSS = 2.0;

        explicit RouteGuideSampler(std::vector<Eigen::Vector2d> route, double sigmaAlong = DEFAULT_SIGMA_ALONG,
                                   double sigmaAcross = DEFAULT_SIGMA_ACROSS);

        /** \brief A sample (see the class description). */
        Eigen::Vector2d sample(ompl::RNG &rng) const;

        const std::vector<Eigen::Vector2d> &route() const { return route_; }
        /** \brief The route's length, m. */
        double length() const { return cumulative_.back(); }

    private:
        std::vector<Eigen::Vector2d> route_;
        std::vector<double> cumulative_; ///< arc length at each point of the route
        double sigmaAlong_;
        double sigmaAcross_;
    };
} // namespace lastmile
