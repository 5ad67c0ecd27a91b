#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "TrackingScenes.h"
#include "lastmile/timing/tracking/MultiTargetTracker.h"
#include "lastmile/timing/tracking/PredictionUncertainty.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    struct Scene
    {
        const char *name;
        std::vector<MovingObstacle> obstacles;
    };

    std::vector<Scene> scenes()
    {
        return {{"perpendicular", perpendicularCrossing()},
                {"head-on", headOnPassing()},
                {"head-on + pedestrian", passingWithPedestrian()},
                {"four targets", fourTargets()}};
    }

    constexpr int SEEDS = 20;

    Detection detectionAt(double x, double y, const ObstacleShape &shape = ObstacleShape::box(4.0, 1.8))
    {
        Detection d;
        d.position = {x, y};
        d.shape = shape;
        return d;
    }

    /** Sum of the stats over seeds 1..SEEDS. */
    TrackingStats sumOverSeeds(const std::vector<MovingObstacle> &obs, const DetectorConfig &dc,
                               const TrackerConfig &tc, const RunSettings &rs)
    {
        TrackingStats total;
        for (int seed = 1; seed <= SEEDS; ++seed)
        {
            const TrackingStats st = runTracking(obs, dc, tc, static_cast<std::uint64_t>(seed), rs);
            total.scans += st.scans;
            total.scoredTargetScans += st.scoredTargetScans;
            total.untrackedTargetScans += st.untrackedTargetScans;
            total.maxError = std::max(total.maxError, st.maxError);
            total.sumSquaredError += st.sumSquaredError;
            total.swaps += st.swaps;
            total.falseTrackScans += st.falseTrackScans;
            total.predictionSamples += st.predictionSamples;
            total.predictionCovered += st.predictionCovered;
        }
        return total;
    }
} // namespace

// 2-4 targets crossing and passing 1.8-3 m apart, 20 seeds each: every target keeps a confirmed
// track within a few sigma, and no track changes target. Tolerance: zero swaps at the nominal noise.
TEST(MultiTargetTracker, CrossingTargetsStayOnTheirTracks)
{
    for (const Scene &scene : scenes())
    {
        SCOPED_TRACE(scene.name);
        const TrackingStats st = sumOverSeeds(scene.obstacles, DetectorConfig(), TrackerConfig(), RunSettings());
        EXPECT_EQ(st.swaps, 0);
        EXPECT_EQ(st.untrackedTargetScans, 0);
        const double rms = std::sqrt(st.sumSquaredError / st.scoredTargetScans);
        EXPECT_LT(rms, 0.1); // below the measurement noise
        // The worst error is the lag right after a standing start (car b of the crossing).
        EXPECT_LT(st.maxError, 0.8);
        // Stale or duplicate confirmed tracks: at most 1 % of the target-scans.
        EXPECT_LE(st.falseTrackScans, st.scoredTargetScans / 100);
        RecordProperty(std::string(scene.name) + "_rms_error", std::to_string(rms));
    }
}

// 20 % missed detections: tracks coast through the gaps and stay on their targets.
TEST(MultiTargetTracker, MissedDetectionsCoast)
{
    DetectorConfig dc;
    dc.missProbability = 0.2;
    for (const Scene &scene : scenes())
    {
        SCOPED_TRACE(scene.name);
        const TrackingStats st = sumOverSeeds(scene.obstacles, dc, TrackerConfig(), RunSettings());
        EXPECT_EQ(st.swaps, 0);
        // A track lost after a standing start is re-confirmed within a few scans: <= 0.1 % untracked.
        EXPECT_LE(st.untrackedTargetScans, st.scoredTargetScans / 1000);
        EXPECT_LT(std::sqrt(st.sumSquaredError / st.scoredTargetScans), 0.12);
    }
}

// One target, detections withheld for 6 scans: the track coasts along its velocity with a growing
// covariance, stays confirmed and takes the target back under the same id.
TEST(MultiTargetTracker, CoastingTrackGrowsItsCovarianceAndReacquires)
{
    MultiTargetTracker tracker;
    std::mt19937_64 rng(3);
    const Detector det({scripted("car", ObstacleShape::box(4.0, 1.8), {{{0.0, 0.0, 0.0}, {20.0, 40.0, 0.0}}})},
                       DetectorConfig());
    for (int k = 0; k <= 30; ++k)
        tracker.processScan(det.detect(0.1 * k, rng));
    ASSERT_EQ(tracker.confirmedTracks().size(), 1u);
    const int id = tracker.confirmedTracks()[0]->id;
    double prevVar = tracker.confirmedTracks()[0]->filter.positionCovariance().trace();
    for (int k = 31; k <= 36; ++k)
    {
        tracker.processScan({0.1 * k, {}});
        ASSERT_EQ(tracker.confirmedTracks().size(), 1u);
        const Track &tr = *tracker.confirmedTracks()[0];
        EXPECT_EQ(tr.consecutiveMisses, k - 30);
        const double var = tr.filter.positionCovariance().trace();
        EXPECT_GT(var, prevVar);
        prevVar = var;
        EXPECT_NEAR(tr.filter.position().x(), 2.0 * 0.1 * k, 0.3); // coasting along its velocity
    }
    for (int k = 37; k <= 40; ++k)
        tracker.processScan(det.detect(0.1 * k, rng));
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_EQ(tracker.tracks()[0].id, id);
    EXPECT_EQ(tracker.tracks()[0].consecutiveMisses, 0);
}

// A target that drives into sensor range late is confirmed within confirmWindow scans of its first
// detection; one that drives out is dropped after maxConsecutiveMisses scans.
TEST(MultiTargetTracker, LateTargetGetsATrackAndLeavingTargetIsDropped)
{
    DetectorConfig dc;
    dc.range = 15.0;
    const TrackerConfig tc;
    for (int seed = 1; seed <= SEEDS; ++seed)
    {
        // "in" enters the 15 m circle at x = -15 (t = 5 s); "out" leaves it at x = 15 (t = 5 s).
        const std::vector<MovingObstacle> obs{
            scripted("in", ObstacleShape::box(4.0, 1.8), {{{0.0, -25.0, 0.0}, {20.0, 15.0, 0.0}}}),
            scripted("out", ObstacleShape::disk(0.35), {{{0.0, 5.0, 3.0}, {10.0, 25.0, 3.0}}})};
        const Detector det(obs, dc);
        MultiTargetTracker tracker(tc);
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
        double firstSeen = NAN, confirmedAt = NAN, outGoneAt = NAN, outLastSeen = NAN;
        for (int k = 0; k <= 100; ++k)
        {
            const double t = 0.1 * k;
            const DetectionScan scan = det.detect(t, rng);
            for (const Detection &d : scan.detections)
            {
                if (d.shape.type == ObstacleShape::Type::Box && std::isnan(firstSeen))
                    firstSeen = t;
                if (d.shape.type == ObstacleShape::Type::Disk)
                    outLastSeen = t;
            }
            tracker.processScan(scan);
            bool haveBox = false, haveDisk = false;
            for (const Track *tr : tracker.confirmedTracks())
                (tr->shape.type == ObstacleShape::Type::Box ? haveBox : haveDisk) = true;
            if (haveBox && std::isnan(confirmedAt))
                confirmedAt = t;
            if (!haveDisk && !std::isnan(outLastSeen) && std::isnan(outGoneAt) && t > 1.0)
                outGoneAt = t;
        }
        ASSERT_FALSE(std::isnan(confirmedAt)) << seed;
        const double scansToConfirm = std::round((confirmedAt - firstSeen) * 10.0) + 1.0;
        EXPECT_LE(scansToConfirm, tc.confirmWindow) << seed;
        EXPECT_GE(scansToConfirm, tc.confirmHits) << seed;
        ASSERT_FALSE(std::isnan(outGoneAt)) << seed;
        const double missesToDrop = std::round((outGoneAt - outLastSeen) * 10.0);
        EXPECT_LE(missesToDrop, tc.maxConsecutiveMisses) << seed;
        EXPECT_GE(missesToDrop, 1.0) << seed;
    }
}

// At 1, 2 and 3 s ahead, the prediction's uncertainty radius covers the true position in >= 95 % of
// the samples (targets moving at constant velocity over the look-ahead; a CV model cannot foresee turns).
TEST(MultiTargetTracker, PredictionsCoverTheTrueFuturePosition)
{
    for (double noise : {0.1, 0.3})
    {
        DetectorConfig dc;
        dc.positionNoiseStd = noise;
        TrackerConfig tc;
        tc.measurementStd = noise;
        int samples = 0, covered = 0;
        for (const Scene &scene : scenes())
        {
            const TrackingStats st = sumOverSeeds(scene.obstacles, dc, tc, RunSettings());
            samples += st.predictionSamples;
            covered += st.predictionCovered;
        }
        ASSERT_GT(samples, 10000);
        const double rate = static_cast<double>(covered) / samples;
        EXPECT_GE(rate, 0.95) << "noise " << noise;
        RecordProperty("coverage_noise_" + std::to_string(noise), std::to_string(rate));
    }
}

TEST(MultiTargetTracker, PredictionsFollowTheTrackEstimate)
{
    MultiTargetTracker tracker;
    std::mt19937_64 rng(8);
    const Detector det({scripted("car", ObstacleShape::box(4.0, 1.8), {{{0.0, 0.0, 0.0}, {10.0, 20.0, 20.0}}}),
                        scripted("walker", ObstacleShape::disk(0.35), {{{0.0, 10.0, -5.0}, {10.0, 10.0, -5.0}}})},
                       DetectorConfig());
    for (int k = 0; k <= 20; ++k)
        tracker.processScan(det.detect(0.1 * k, rng));
    const ObstacleList preds = tracker.predictions();
    ASSERT_EQ(preds.size(), 2u);
    for (const auto &p : preds)
    {
        const Pose2 now = p->poseAt(2.0);
        if (p->shape().type == ObstacleShape::Type::Box)
        {
            EXPECT_NEAR(now.theta, M_PI / 4, 0.1); // heading along the velocity (2, 2)
            const Pose2 later = p->poseAt(3.0);
            EXPECT_NEAR(later.x - now.x, 2.0, 0.3);
            EXPECT_NEAR(later.y - now.y, 2.0, 0.3);
            EXPECT_DOUBLE_EQ(p->shape().length, 4.0);
        }
        else
        {
            EXPECT_NEAR(now.x, 10.0, 0.2); // a standing pedestrian stays put
            EXPECT_DOUBLE_EQ(p->shape().radius, 0.35);
        }
        EXPECT_TRUE(p->hasUncertainty());
        EXPECT_LT(p->uncertaintyRadius(2.0), p->uncertaintyRadius(3.0));
        EXPECT_LT(p->uncertaintyRadius(3.0), p->uncertaintyRadius(5.0));
    }
}

// A standing car seen with 0.1 m noise gets a velocity estimate of noise. With standingSpeed its
// prediction stands (and covers the dropped estimate with faster uncertainty growth); a car at 2 m/s
// is predicted as before. Off by default.
TEST(MultiTargetTracker, SlowTracksArePredictedToStandWhenAsked)
{
    const Detector det({scripted("parked", ObstacleShape::box(4.0, 1.8), {{{0.0, 5.0, 0.0}, {10.0, 5.0, 0.0}}}),
                        scripted("driving", ObstacleShape::box(4.0, 1.8), {{{0.0, 0.0, 20.0}, {10.0, 20.0, 20.0}}})},
                       DetectorConfig());
    TrackerConfig standing;
    standing.standingSpeed = 0.3;
    standing.standingReleaseSpeed = 0.6;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        MultiTargetTracker plain, asked(standing);
        std::mt19937_64 rngA(seed), rngB(seed);
        for (int k = 0; k <= 30; ++k)
        {
            plain.processScan(det.detect(0.1 * k, rngA));
            asked.processScan(det.detect(0.1 * k, rngB));
        }
        ASSERT_EQ(plain.confirmedTracks().size(), 2u);
        ASSERT_EQ(asked.confirmedTracks().size(), 2u);
        for (std::size_t i = 0; i < 2; ++i)
        {
            const Track &a = *plain.confirmedTracks()[i], &b = *asked.confirmedTracks()[i];
            const ConstantVelocityPrediction pa = plain.prediction(a), pb = asked.prediction(b);
            const double speed = b.filter.velocity().norm();
            const Eigen::Vector2d here = b.filter.position();
            const Pose2 later = pb.poseAt(3.0 + 10.0);
            EXPECT_FALSE(a.standing);
            EXPECT_EQ(b.standing, here.y() < 10.0) << "seed " << seed << ": only the parked car stands";
            if (b.standing)
            {
                EXPECT_DOUBLE_EQ(later.x, here.x()) << "seed " << seed;
                EXPECT_DOUBLE_EQ(later.y, here.y()) << "seed " << seed;
                // The radius outgrows the plain one by the dropped speed times the look-ahead, nearly.
                const double tau = 10.0;
                EXPECT_GE(pb.uncertaintyRadius(3.0 + tau), pa.uncertaintyRadius(3.0 + tau) + 0.9 * speed * tau);
                EXPECT_GE(pb.uncertaintyRadius(3.0 + tau), pa.uncertaintyRadius(3.0 + tau));
            }
            else
            {
                EXPECT_GT(speed, 1.0) << "seed " << seed; // only the driving car is fast
                const Pose2 plainLater = pa.poseAt(3.0 + 10.0);
                EXPECT_DOUBLE_EQ(later.x, plainLater.x);
                EXPECT_DOUBLE_EQ(later.y, plainLater.y);
                EXPECT_DOUBLE_EQ(pb.uncertaintyRadius(13.0), pa.uncertaintyRadius(13.0));
            }
        }
        // The parked car's plain prediction drifts with its noisy velocity estimate.
        for (const Track *t : plain.confirmedTracks())
        {
            if (t->filter.position().y() < 10.0)
            {
                EXPECT_NE(plain.prediction(*t).poseAt(13.0).x, t->filter.position().x());
            }
        }
    }
}

// Hysteresis: a stopped car's speed estimate is noise up to ~0.3 m/s at 0.1 m noise. With the
// release at 0.6 m/s it stands for the whole stop (a single threshold at 0.3 flickers back to
// moving in some seeds), and it moves again within 3 s of driving off.
TEST(MultiTargetTracker, AStandingTrackMovesAgainOnlyAboveTheReleaseSpeed)
{
    // 0-4 s at 2 m/s, 4-14 s stopped at x = 8, then driving off: 0.5 m/s for 1 s, 1.5 m/s for 1 s, 2 m/s
    // (a jump from 0 to 2 m/s would leave the tracker's gate).
    const Detector det({scripted("car", ObstacleShape::box(4.0, 1.8),
                                 {{{0.0, 0.0, 0.0},
                                   {4.0, 8.0, 0.0},
                                   {14.0, 8.0, 0.0},
                                   {15.0, 8.5, 0.0},
                                   {16.0, 10.0, 0.0},
                                   {18.0, 14.0, 0.0}}})},
                       DetectorConfig());
    auto flickersWhileStopped = [&](double release, std::uint64_t seed)
    {
        TrackerConfig c;
        c.standingSpeed = 0.3;
        c.standingReleaseSpeed = release;
        MultiTargetTracker tracker(c);
        std::mt19937_64 rng(seed);
        bool flickered = false, movingAtTheEnd = false;
        for (int k = 0; k <= 170; ++k)
        {
            const double t = 0.1 * k;
            tracker.processScan(det.detect(t, rng));
            if (tracker.confirmedTracks().size() != 1)
                continue;
            const Track &track = *tracker.confirmedTracks().front();
            if (t > 1.0 && t < 4.0)
            {
                EXPECT_FALSE(track.standing) << "seed " << seed << " t " << t;
            }
            if (t > 6.0 && t < 14.0)
                flickered = flickered || !track.standing;
            if (t > 16.9)
                movingAtTheEnd = !track.standing;
        }
        EXPECT_TRUE(movingAtTheEnd) << "seed " << seed << " release " << release;
        return flickered;
    };
    int singleThresholdFlickers = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        EXPECT_FALSE(flickersWhileStopped(0.6, seed)) << "seed " << seed;
        singleThresholdFlickers += flickersWhileStopped(0.0, seed) ? 1 : 0;
    }
    EXPECT_GT(singleThresholdFlickers, 0) << "the test needs a stop whose estimate crosses 0.3 m/s";
}

TEST(MultiTargetTracker, DiskAndBoxDetectionsAreNotAssociated)
{
    MultiTargetTracker tracker;
    for (int k = 0; k < 5; ++k)
        tracker.processScan({0.1 * k, {detectionAt(0.0, 0.0)}});
    ASSERT_EQ(tracker.confirmedTracks().size(), 1u);
    // A pedestrian reported right at the car's estimate starts its own track; the car coasts.
    tracker.processScan({0.5, {detectionAt(0.05, 0.0, ObstacleShape::disk(0.3))}});
    ASSERT_EQ(tracker.tracks().size(), 2u);
    EXPECT_EQ(tracker.tracks()[0].consecutiveMisses, 1);
    EXPECT_EQ(tracker.tracks()[1].shape.type, ObstacleShape::Type::Disk);
    EXPECT_FALSE(tracker.tracks()[1].confirmed());
}

TEST(MultiTargetTracker, SameSeedSameTracks)
{
    const TrackingStats a = runTracking(fourTargets(), DetectorConfig(), TrackerConfig(), 77, RunSettings());
    const TrackingStats b = runTracking(fourTargets(), DetectorConfig(), TrackerConfig(), 77, RunSettings());
    EXPECT_EQ(a.sumSquaredError, b.sumSquaredError);
    EXPECT_EQ(a.predictionCovered, b.predictionCovered);
}

TEST(MultiTargetTracker, BadInputIsRejected)
{
    MultiTargetTracker tracker;
    tracker.processScan({1.0, {detectionAt(0.0, 0.0)}});
    EXPECT_THROW(tracker.processScan({0.5, {}}), std::invalid_argument);
    EXPECT_THROW(tracker.processScan({NAN, {}}), std::invalid_argument);
    EXPECT_THROW(tracker.processScan({1.1, {detectionAt(NAN, 0.0)}}), std::invalid_argument);
    EXPECT_THROW(tracker.processScan({1.1, {detectionAt(0.0, 0.0, ObstacleShape::box(0.0, 1.0))}}),
                 std::invalid_argument);
    EXPECT_THROW(tracker.processScan({1.1, {detectionAt(0.0, 0.0, ObstacleShape::disk(-1.0))}}), std::invalid_argument);
    EXPECT_EQ(tracker.tracks().size(), 1u); // rejected scans change nothing
    EXPECT_DOUBLE_EQ(tracker.lastScanTime(), 1.0);

    auto bad = [](auto mutate)
    {
        TrackerConfig c;
        mutate(c);
        return c;
    };
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.processNoiseDensity = -1.0; })),
                 std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.measurementStd = 0.0; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.confirmHits = 6; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.gateThreshold = NAN; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.maxConsecutiveMisses = 0; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.predictionHorizon = 0.0; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.standingSpeed = -0.1; })), std::invalid_argument);
    EXPECT_THROW(MultiTargetTracker(bad([](TrackerConfig &c) { c.standingReleaseSpeed = NAN; })),
                 std::invalid_argument);
    SensingConfig s;
    s.positionNoiseStd = 0.25;
    EXPECT_DOUBLE_EQ(TrackerConfig::fromSensing(s).measurementStd, 0.25);
    s.positionNoiseStd = 0.0;
    EXPECT_GT(TrackerConfig::fromSensing(s).measurementStd, 0.0);
}
