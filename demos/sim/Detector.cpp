#include "sim/Detector.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/replanning/OcclusionPhantom.h"
#include "lastmile/timing/tracking/RandomDraws.h"

namespace lastmile::sim
{
    void DetectorConfig::validate() const
    {
        auto need = [](bool ok, const char *what)
        {
            if (!ok)
                throw std::invalid_argument(std::string("detector config: ") + what);
        };
        need(positionNoiseStd >= 0.0 && std::isfinite(positionNoiseStd), "positionNoiseStd must be finite and >= 0");
        need(headingNoiseStd >= 0.0 && std::isfinite(headingNoiseStd), "headingNoiseStd must be finite and >= 0");
        need(missProbability >= 0.0 && missProbability <= 1.0, "missProbability must be in [0, 1]");
        need(range > 0.0, "range must be > 0 (infinity allowed)");
    }

    Detector::Detector(std::vector<MovingObstacle> obstacles, const DetectorConfig &config)
        : obstacles_(std::move(obstacles)), config_(config)
    {
        config_.validate();
        for (const MovingObstacle &o : obstacles_)
            if (o.trajectory.empty())
                throw std::invalid_argument("detector: moving obstacle '" + o.id + "' has no trajectory");
    }

    bool Detector::occluded(const Eigen::Vector2d &sensor, const Eigen::Vector2d &target) const
    {
        return replanning::lineOfSightBlocked(occluders_, sensor, target);
    }

    timing::DetectionScan Detector::detect(double t, std::mt19937_64 &rng, const Eigen::Vector2d &sensor) const
    {
        if (!std::isfinite(t) || !sensor.allFinite())
            throw std::invalid_argument("detector: scan time and sensor position must be finite");
        timing::DetectionScan scan;
        scan.t = t;
        for (const MovingObstacle &o : obstacles_)
        {
            const Pose2 truth = o.trajectory.poseAt(t);
            const Eigen::Vector2d centre(truth.x, truth.y);
            // The miss draw is made for every obstacle, seen or not, so that one obstacle's
            // visibility does not shift the random stream of the others.
            const bool missed = timing::uniform01(rng) < config_.missProbability;
            const double nx = timing::standardNormal(rng), ny = timing::standardNormal(rng);
            const double nh = o.shape.type == ObstacleShape::Type::Box ? timing::standardNormal(rng) : 0.0;
            if (missed || (centre - sensor).norm() > config_.range || occluded(sensor, centre))
                continue;
            timing::Detection d;
            d.position = centre + config_.positionNoiseStd * Eigen::Vector2d(nx, ny);
            d.shape = o.shape;
            d.heading = o.shape.type == ObstacleShape::Type::Box
                            ? normalizeAngle(truth.theta + config_.headingNoiseStd * nh)
                            : 0.0;
            scan.detections.push_back(d);
        }
        // Fisher-Yates with platform-independent draws.
        for (std::size_t i = scan.detections.size(); i > 1; --i)
            std::swap(scan.detections[i - 1], scan.detections[timing::uniformIndex(rng, i)]);
        return scan;
    }
} // namespace lastmile::sim
