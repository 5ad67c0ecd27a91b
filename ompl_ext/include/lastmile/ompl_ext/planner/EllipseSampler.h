#pragma once

#include <Eigen/Core>
#include <ompl/util/RandomNumbers.h>

namespace lastmile
{
    /**
     * \brief Uniform samples inside an ellipse with foci \e f1 and \e f2 (the start and goal positions).
     *
     * With focal half-distance c = |f2 - f1| / 2 and eccentricity e in (0, 1), the semi-major axis is
     * a = max(c / e, minSemiMajor) and the semi-minor axis b = sqrt(a^2 - c^2): a smaller eccentricity
     * gives a rounder, larger region. \e minSemiMajor keeps the region usable when start and goal
     * (nearly) coincide.
     */
    class EllipseSampler
    {
    public:
        /** \throws std::invalid_argument for e outside (0, 1), non-finite foci or minSemiMajor <= 0 */
        EllipseSampler(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2, double eccentricity, double minSemiMajor);

        /**
         * \brief The informed set of a path of length \e transverseDiameter between \e f1 and \e f2: the
         * points p with |p - f1| + |p - f2| <= transverseDiameter, where every shorter path lies
         * (semi-major axis transverseDiameter / 2, at least the focal half-distance).
         * \throws std::invalid_argument for non-finite foci or a diameter that is not a positive number
         */
        static EllipseSampler informedSet(const Eigen::Vector2d &f1, const Eigen::Vector2d &f2,
                                          double transverseDiameter);

        /** \brief A point uniformly distributed in the ellipse. */
        Eigen::Vector2d sample(ompl::RNG &rng) const;

        /** \brief True when \e p lies in the closed ellipse (sum of focal distances <= 2a, with rounding slack). */
        bool contains(const Eigen::Vector2d &p) const;

        double semiMajor() const { return a_; }
        double semiMinor() const { return b_; }
        const Eigen::Vector2d &centre() const { return centre_; }

    private:
        Eigen::Vector2d f1_, f2_, centre_, axis_;
        double a_, b_;
    };
} // namespace lastmile
