#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Scenario.h"

#include "../ompl/PathMetrics.h"

namespace lastmile::bench
{
    /** \brief Curvature beyond which a steering excursion counts for wiggles, 1/m. */
    constexpr double WIGGLE_CURVATURE = 0.03;

    /**
     * \brief Change of curvature between consecutive samples that counts as a jump, 1/m. A path that
     * keeps a curvature-rate limit of 0.15 1/m^2 changes by at most 0.0075 1/m between samples 5 cm
     * apart, so at that spacing only a discontinuity (a Dubins or Reeds-Shepp join) reaches it.
     */
    constexpr double CURVATURE_JUMP = 0.05;

    /** \brief Largest sample spacing the dense footprint check accepts, m. */
    constexpr double DENSE_CHECK_SPACING = 0.05;

    /**
     * \brief Steering wiggles: the number of sign changes between consecutive curvature excursions
     * beyond \e threshold. Walking the samples, an excursion is a sample with |kappa| > threshold; each
     * excursion whose sign differs from the previous excursion's counts one. Curvature that stays
     * within the threshold between them does not reset the count (left, straight, left is no wiggle;
     * left, straight, right is one).
     */
    int curvatureWiggles(const std::vector<PathSample> &samples, double threshold = WIGGLE_CURVATURE);

    /** \brief curvatureWiggles() per 100 m of driven length (0 for a path shorter than 1 mm). */
    double wigglesPer100m(const std::vector<PathSample> &samples, double threshold = WIGGLE_CURVATURE);

    /** \brief Number of samples whose curvature differs from the previous sample's by more than \e threshold. */
    int curvatureJumps(const std::vector<PathSample> &samples, double threshold = CURVATURE_JUMP);

    /**
     * \brief The largest |kappa_i - kappa_{i-1}| / (s_i - s_{i-1}) over consecutive samples, 1/m^2;
     * infinity when the curvature changes between two samples at the same arc length (a discontinuity).
     */
    double maxCurvatureRate(const std::vector<PathSample> &samples);

    /**
     * \brief The independent dense check of a path from any planner: samples at most
     * DENSE_CHECK_SPACING apart (position and arc length), the exact car rectangle inside the bounds
     * and touching no static obstacle at every sample (exact geometry, Geometry2D), the first sample
     * at the start pose and the last inside the goal region. Returns the first failed check, or an
     * empty string when the path passes.
     */
    std::string firstFootprintViolation(const Scenario &sc, const std::vector<PathSample> &samples);
} // namespace lastmile::bench
