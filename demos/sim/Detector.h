#pragma once

#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/StaticObstacles.h"
#include "lastmile/timing/tracking/Detection.h"

namespace lastmile::sim
{
    /** \brief The simulated sensor's error model. */
    struct DetectorConfig
    {
        /** Gaussian noise per axis on the centre position, m (the scenario's sensing.position_noise_std). */
        double positionNoiseStd{0.1};
        /** Gaussian noise on a box's reported orientation, rad. */
        double headingNoiseStd{0.05};
        /** Probability that an obstacle is not reported in a scan (independent per obstacle and scan). */
        double missProbability{0.0};
        /** Obstacles whose centre is farther than this from the sensor are not seen, m. */
        double range{std::numeric_limits<double>::infinity()};

        /** \throws std::invalid_argument naming the first bad field */
        void validate() const;
    };

    /**
     * \brief Sensor simulation: noisy, anonymous detections of the true moving obstacles.
     *
     * An obstacle is seen when its centre is within range of the sensor and the straight line from
     * the sensor to its centre crosses no occluder (static disks and polygons; set with
     * setOccluders(); the replanning loop's own test, replanning::lineOfSightBlocked()). A seen obstacle is then
     * dropped with missProbability, else reported with noisy position (and heading). The reports are shuffled, so their
     * order says nothing about identity. Random draws, in this order: per obstacle in list order, one uniform (miss),
     * then two normals (x, y noise) and, for a box, one normal (heading), drawn whether the obstacle is seen or not so
     * that hiding one obstacle never shifts another's noise; then the shuffle. The same
     * seed gives the same scans on every platform (RandomDraws.h).
     */
    class Detector
    {
    public:
        /** \throws std::invalid_argument for a bad config or an obstacle with an empty trajectory */
        Detector(std::vector<MovingObstacle> obstacles, const DetectorConfig &config);

        /** \brief Static obstacles that block the line of sight (grids and point sets are ignored). */
        void setOccluders(std::vector<StaticObstacle> occluders) { occluders_ = std::move(occluders); }

        /** \brief One scan at time \e t from a sensor at \e sensor. \throws std::invalid_argument for a non-finite t */
        timing::DetectionScan detect(double t, std::mt19937_64 &rng,
                                     const Eigen::Vector2d &sensor = Eigen::Vector2d::Zero()) const;

        /** \brief True when the line of sight from \e sensor to \e target crosses an occluder. */
        bool occluded(const Eigen::Vector2d &sensor, const Eigen::Vector2d &target) const;

        const std::vector<MovingObstacle> &obstacles() const { return obstacles_; }
        const DetectorConfig &config() const { return config_; }

    private:
        std::vector<MovingObstacle> obstacles_;
        DetectorConfig config_;
        std::vector<StaticObstacle> occluders_;
    };
} // namespace lastmile::sim
