#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/timing/tracking/MultiTargetTracker.h"
#include "sim/Detector.h"

namespace lastmile::timing::test
{
    // The detections come from the simulated sensor of the closed-loop harness.
    using sim::Detector;
    using sim::DetectorConfig;

    /** An obstacle through (t, x, y) waypoints, headings along the motion. */
    inline MovingObstacle scripted(const std::string &id, const ObstacleShape &shape,
                                   const std::vector<std::array<double, 3>> &txy)
    {
        std::vector<Waypoint> w;
        for (std::size_t i = 0; i < txy.size(); ++i)
        {
            const std::size_t a = i + 1 < txy.size() ? i : i - 1, b = a + 1;
            const double theta = txy.size() > 1 ? std::atan2(txy[b][2] - txy[a][2], txy[b][1] - txy[a][1]) : 0.0;
            w.push_back({txy[i][0], {txy[i][1], txy[i][2], theta}});
        }
        return {id, shape, ScriptedTrajectory(w)};
    }

    /** What one closed tracking run measured (ground truth vs confirmed tracks). */
    struct TrackingStats
    {
        int scans{0};
        /** Scans x targets where the target was being scored (visible long enough). */
        int scoredTargetScans{0};
        /** ... of which no confirmed track was within matchRadius of the target. */
        int untrackedTargetScans{0};
        /** Largest distance from a scored target to its nearest confirmed track, m. */
        double maxError{0.0};
        double sumSquaredError{0.0};
        /** Changes of the nearest true target of a confirmed track (an identity swap). */
        int swaps{0};
        /** Confirmed tracks with no target within matchRadius (false or stale tracks), counted per scan. */
        int falseTrackScans{0};
        /** Predictions scored at 1-3 s ahead, and those whose uncertainty radius covered the truth. */
        int predictionSamples{0};
        int predictionCovered{0};
        /** The scan time at which each target first had a confirmed track within matchRadius (NaN: never). */
        std::vector<double> firstTrackedAt;
        int confirmedAtEnd{0};
    };

    /** Settings of runTracking(). */
    struct RunSettings
    {
        double t0{0.0};
        double t1{20.0};
        double rateHz{10.0};
        /** A target is scored once it has been in sensor view for this long, s. */
        double warmup{1.0};
        double matchRadius{1.0};
        /** Score predictions at these look-ahead times, s (skipped when empty). */
        std::vector<double> lookAheads{1.0, 2.0, 3.0};
        /** Only score predictions of targets moving at constant velocity over [t, t + lookAhead]. */
        bool predictionsOnStraightMotionOnly{true};
        Eigen::Vector2d sensor{Eigen::Vector2d::Zero()};
    };

    inline bool constantVelocityOver(const ScriptedTrajectory &tr, double ta, double tb)
    {
        const Eigen::Vector2d v = tr.velocityAt(ta);
        for (const Waypoint &w : tr.waypoints())
            if (w.t > ta && w.t < tb && (tr.velocityAt(w.t) - v).norm() > 1e-9)
                return false;
        return (tr.velocityAt(tb - 1e-9) - v).norm() <= 1e-9;
    }

    /** Drive a Detector and a MultiTargetTracker over [t0, t1] and score the tracks against the truth. */
    inline TrackingStats runTracking(const std::vector<MovingObstacle> &truth, const DetectorConfig &detectorConfig,
                                     const TrackerConfig &trackerConfig, std::uint64_t seed, const RunSettings &run)
    {
        const Detector detector(truth, detectorConfig);
        MultiTargetTracker tracker(trackerConfig);
        std::mt19937_64 rng(seed);
        TrackingStats st;
        st.firstTrackedAt.assign(truth.size(), std::numeric_limits<double>::quiet_NaN());
        std::vector<double> inViewSince(truth.size(), std::numeric_limits<double>::quiet_NaN());
        std::map<int, int> label; // track id -> nearest target index
        const int steps = static_cast<int>(std::floor((run.t1 - run.t0) * run.rateHz + 1e-9));
        for (int k = 0; k <= steps; ++k)
        {
            const double t = run.t0 + k / run.rateHz;
            tracker.processScan(detector.detect(t, rng, run.sensor));
            ++st.scans;
            const std::vector<const Track *> confirmed = tracker.confirmedTracks();
            std::vector<Eigen::Vector2d> truePos;
            for (std::size_t i = 0; i < truth.size(); ++i)
            {
                const Pose2 p = truth[i].trajectory.poseAt(t);
                truePos.emplace_back(p.x, p.y);
                const bool inView = (truePos.back() - run.sensor).norm() <= detectorConfig.range;
                if (!inView)
                    inViewSince[i] = std::numeric_limits<double>::quiet_NaN();
                else if (std::isnan(inViewSince[i]))
                    inViewSince[i] = t;
            }
            for (std::size_t i = 0; i < truth.size(); ++i)
            {
                double best = std::numeric_limits<double>::infinity();
                for (const Track *tr : confirmed)
                    best = std::min(best, (tr->filter.position() - truePos[i]).norm());
                if (best <= run.matchRadius && std::isnan(st.firstTrackedAt[i]))
                    st.firstTrackedAt[i] = t;
                if (std::isnan(inViewSince[i]) || t - inViewSince[i] < run.warmup)
                    continue;
                ++st.scoredTargetScans;
                if (best > run.matchRadius)
                    ++st.untrackedTargetScans;
                else
                {
                    st.maxError = std::max(st.maxError, best);
                    st.sumSquaredError += best * best;
                }
            }
            for (const Track *tr : confirmed)
            {
                int nearest = -1;
                double best = run.matchRadius;
                for (std::size_t i = 0; i < truth.size(); ++i)
                {
                    const double d = (tr->filter.position() - truePos[i]).norm();
                    if (d <= best)
                        best = d, nearest = static_cast<int>(i);
                }
                if (nearest < 0)
                {
                    ++st.falseTrackScans;
                    continue;
                }
                const auto it = label.find(tr->id);
                if (it == label.end())
                    label[tr->id] = nearest;
                else if (it->second != nearest)
                {
                    ++st.swaps;
                    it->second = nearest;
                }
                if (std::isnan(inViewSince[static_cast<std::size_t>(nearest)]) ||
                    t - inViewSince[static_cast<std::size_t>(nearest)] < run.warmup)
                    continue;
                const ConstantVelocityPrediction pred = tracker.prediction(*tr);
                const ScriptedTrajectory &traj = truth[static_cast<std::size_t>(nearest)].trajectory;
                for (double la : run.lookAheads)
                {
                    if (run.predictionsOnStraightMotionOnly && !constantVelocityOver(traj, t, t + la))
                        continue;
                    const Pose2 p = traj.poseAt(t + la), q = pred.poseAt(t + la);
                    ++st.predictionSamples;
                    st.predictionCovered += std::hypot(p.x - q.x, p.y - q.y) <= pred.uncertaintyRadius(t + la);
                }
            }
        }
        st.confirmedAtEnd = static_cast<int>(tracker.confirmedTracks().size());
        return st;
    }
} // namespace lastmile::timing::test
