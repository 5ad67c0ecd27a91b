#include "lastmile/timing/tracking/MultiTargetTracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lastmile/timing/tracking/Assignment.h"
#include "lastmile/timing/tracking/PredictionUncertainty.h"

namespace lastmile::timing
{
    namespace
    {
        void checkDetection(const Detection &d, std::size_t index)
        {
            const ObstacleShape &s = d.shape;
            const bool sizeOk =
                s.type == ObstacleShape::Type::Disk
                    ? (s.radius > 0.0 && std::isfinite(s.radius))
                    : (s.length > 0.0 && s.width > 0.0 && std::isfinite(s.length) && std::isfinite(s.width));
            if (!d.position.allFinite() || !std::isfinite(d.heading))
                throw std::invalid_argument("tracker: detection " + std::to_string(index) +
                                            " has a non-finite position or heading");
            if (!sizeOk)
                throw std::invalid_argument("tracker: detection " + std::to_string(index) +
                                            " has a non-positive or non-finite shape size");
        }

        int popcount(std::uint32_t v)
        {
            int n = 0;
            for (; v != 0; v &= v - 1)
                ++n;
            return n;
        }
    } // namespace

    MultiTargetTracker::MultiTargetTracker(const TrackerConfig &config)
        : config_(config), lastScanTime_(-std::numeric_limits<double>::infinity())
    {
        config_.validate();
    }

    std::vector<const Track *> MultiTargetTracker::confirmedTracks() const
    {
        std::vector<const Track *> out;
        for (const Track &t : tracks_)
            if (t.confirmed())
                out.push_back(&t);
        return out;
    }

    bool MultiTargetTracker::gateAllows(const Track &track, const Detection &d) const
    {
        if (config_.requireSameShapeType && track.shape.type != d.shape.type)
            return false;
        return track.filter.mahalanobisSquared(d.position) <= config_.gateThreshold;
    }

    void MultiTargetTracker::birth(const Detection &d, double t)
    {
        Track track;
        track.id = nextId_++;
        track.filter = ConstantVelocityKalmanFilter(config_.processNoiseDensity, config_.measurementStd);
        track.filter.initialize(d.position, config_.initialVelocityStd);
        track.shape = d.shape;
        track.reportedHeading = d.heading;
        track.bornAt = track.lastHitAt = t;
        track.hits = 1;
        track.hitHistory = 1u;
        track.scansSinceBirth = 1;
        tracks_.push_back(track);
    }

    void MultiTargetTracker::processScan(const DetectionScan &scan)
    {
        if (!std::isfinite(scan.t))
            throw std::invalid_argument("tracker: scan time must be finite");
        if (scan.t < lastScanTime_)
            throw std::invalid_argument("tracker: scan times must not decrease (" + std::to_string(scan.t) + " after " +
                                        std::to_string(lastScanTime_) + ")");
        for (std::size_t j = 0; j < scan.detections.size(); ++j)
            checkDetection(scan.detections[j], j);

        for (Track &track : tracks_)
            track.filter.predict(scan.t - lastScanTime_);
        lastScanTime_ = scan.t;

        const auto n = static_cast<Eigen::Index>(tracks_.size());
        const auto m = static_cast<Eigen::Index>(scan.detections.size());
        Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, m, std::numeric_limits<double>::infinity());
        for (Eigen::Index i = 0; i < n; ++i)
            for (Eigen::Index j = 0; j < m; ++j)
            {
                const Track &track = tracks_[static_cast<std::size_t>(i)];
                const Detection &d = scan.detections[static_cast<std::size_t>(j)];
                if (gateAllows(track, d))
                    cost(i, j) = track.filter.mahalanobisSquared(d.position);
            }
        const std::vector<int> match = solveAssignment(cost, config_.gateThreshold);

        std::vector<char> used(static_cast<std::size_t>(m), 0);
        for (std::size_t i = 0; i < tracks_.size(); ++i)
        {
            Track &track = tracks_[i];
            track.hitHistory <<= 1;
            ++track.scansSinceBirth;
            if (match[i] < 0)
            {
                ++track.consecutiveMisses;
                continue;
            }
            const Detection &d = scan.detections[static_cast<std::size_t>(match[i])];
            used[static_cast<std::size_t>(match[i])] = 1;
            track.filter.update(d.position);
            track.shape = d.shape;
            track.reportedHeading = d.heading;
            track.lastHitAt = scan.t;
            ++track.hits;
            track.consecutiveMisses = 0;
            track.hitHistory |= 1u;
        }
        for (Track &track : tracks_)
        {
            const double speed = track.filter.velocity().norm();
            if (speed < config_.standingSpeed)
                track.standing = true;
            else if (speed > std::max(config_.standingReleaseSpeed, config_.standingSpeed))
                track.standing = false;
        }
        applyLifecycle();
        for (std::size_t j = 0; j < used.size(); ++j)
            if (!used[j])
                birth(scan.detections[j], scan.t);
    }

    void MultiTargetTracker::applyLifecycle()
    {
        const std::uint32_t window = config_.confirmWindow >= 32 ? 0xffffffffu : ((1u << config_.confirmWindow) - 1u);
        const double maxVar = config_.maxPositionStd * config_.maxPositionStd;
        std::vector<Track> alive;
        alive.reserve(tracks_.size());
        for (Track &track : tracks_)
        {
            if (largestEigenvalue2(track.filter.positionCovariance()) > maxVar)
                continue;
            if (track.confirmed())
            {
                if (track.consecutiveMisses >= config_.maxConsecutiveMisses)
                    continue;
            }
            else
            {
                const int hitsInWindow = popcount(track.hitHistory & window);
                if (hitsInWindow >= config_.confirmHits)
                    track.status = Track::Status::Confirmed;
                else
                {
                    // Scans left before the birth hit slides out of the window: if even hits in all of
                    // them cannot reach confirmHits, the hypothesis is dead.
                    const int left = std::max(0, config_.confirmWindow - track.scansSinceBirth);
                    if (hitsInWindow + left < config_.confirmHits)
                        continue;
                }
            }
            alive.push_back(track);
        }
        tracks_.swap(alive);
    }

    ConstantVelocityPrediction MultiTargetTracker::prediction(const Track &track) const
    {
        const ConstantVelocityKalmanFilter &f = track.filter;
        const PredictionUncertainty u = boundPredictionUncertainty(
            f.covariance(), config_.processNoiseDensity, config_.predictionReferenceTime, config_.predictionHorizon);
        const Eigen::Vector2d v = f.velocity();
        const double speed = v.norm();
        const double speedStd = std::sqrt(std::max(0.0, largestEigenvalue2(f.velocityCovariance())));
        double heading = track.reportedHeading;
        double headingStd = config_.reportedHeadingStd;
        if (speed > config_.minHeadingSpeed && speed > 2.0 * speedStd)
        {
            heading = std::atan2(v.y(), v.x());
            headingStd = std::min(1.0, speedStd / speed);
        }
        double sigma0 = u.sigma0;
        if (track.shape.type == ObstacleShape::Type::Box)
        {
            const CircleFootprint cover(track.shape.length, track.shape.width);
            if (cover.circleCount() > 1)
            {
                const double endShift = track.shape.length / 3.0 * headingStd;
                sigma0 = std::hypot(sigma0, endShift);
            }
        }
        const Eigen::Vector2d p = f.position();
        if (track.standing)
        {
            // Standing: the radius k sigma grows by at least |v| per second more in the long run
            // (k (sigmaRate + |v| / k) tau), which covers the dropped estimate.
            const double k = config_.predictionSigmaScale;
            const double sigmaRate = k > 0.0 ? u.sigmaRate + speed / k : u.sigmaRate;
            return ConstantVelocityPrediction(track.shape, lastScanTime_, Pose2{p.x(), p.y(), heading},
                                              Eigen::Vector2d::Zero(), sigma0, sigmaRate, k);
        }
        return ConstantVelocityPrediction(track.shape, lastScanTime_, Pose2{p.x(), p.y(), heading}, v, sigma0,
                                          u.sigmaRate, config_.predictionSigmaScale);
    }

    ObstacleList MultiTargetTracker::predictions() const
    {
        ObstacleList out;
        for (const Track &track : tracks_)
            if (track.confirmed())
                out.push_back(std::make_shared<ConstantVelocityPrediction>(prediction(track)));
        return out;
    }
} // namespace lastmile::timing
