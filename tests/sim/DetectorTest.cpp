#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../timing/tracking/TrackingTestSupport.h"
#include "sim/Detector.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;
using namespace lastmile::sim;

namespace
{
    std::vector<MovingObstacle> twoObstacles()
    {
        return {scripted("car", ObstacleShape::box(4.0, 1.8), {{{0.0, 0.0, 0.0}, {10.0, 20.0, 0.0}}}),
                scripted("walker", ObstacleShape::disk(0.3), {{{0.0, 5.0, -5.0}, {10.0, 5.0, 5.0}}})};
    }
} // namespace

TEST(Detector, NoiseHasTheConfiguredMeanAndStandardDeviation)
{
    DetectorConfig cfg;
    cfg.positionNoiseStd = 0.2;
    cfg.headingNoiseStd = 0.05;
    const Detector det({scripted("car", ObstacleShape::box(4.0, 1.8), {{{0.0, 1.0, 2.0}, {10.0, 21.0, 2.0}}})}, cfg);
    std::mt19937_64 rng(17);
    const int N = 20000;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, sh = 0, shh = 0;
    for (int i = 0; i < N; ++i)
    {
        const double t = 0.1 * (i % 100);
        const DetectionScan scan = det.detect(t, rng);
        ASSERT_EQ(scan.detections.size(), 1u);
        const Detection &d = scan.detections[0];
        EXPECT_EQ(d.shape.type, ObstacleShape::Type::Box);
        const double ex = d.position.x() - (1.0 + 2.0 * t), ey = d.position.y() - 2.0;
        sx += ex, sy += ey, sxx += ex * ex, syy += ey * ey, sxy += ex * ey;
        sh += d.heading, shh += d.heading * d.heading;
    }
    EXPECT_NEAR(sx / N, 0.0, 4 * 0.2 / std::sqrt(N));
    EXPECT_NEAR(sy / N, 0.0, 4 * 0.2 / std::sqrt(N));
    EXPECT_NEAR(std::sqrt(sxx / N), 0.2, 0.2 * 0.03);
    EXPECT_NEAR(std::sqrt(syy / N), 0.2, 0.2 * 0.03);
    EXPECT_NEAR(sxy / N, 0.0, 0.04 * 0.04 * 1.0);
    EXPECT_NEAR(std::sqrt(shh / N), 0.05, 0.05 * 0.03);
}

TEST(Detector, MissProbabilityAndDeterminism)
{
    DetectorConfig cfg;
    cfg.missProbability = 0.2;
    const Detector det(twoObstacles(), cfg);
    std::mt19937_64 rng(5);
    const int scans = 10000;
    int seen = 0, carFirst = 0;
    for (int i = 0; i < scans; ++i)
    {
        const DetectionScan s = det.detect(0.1 * (i % 50), rng);
        seen += static_cast<int>(s.detections.size());
        if (s.detections.size() == 2)
            carFirst += s.detections[0].shape.type == ObstacleShape::Type::Box;
    }
    const double rate = static_cast<double>(seen) / (2.0 * scans);
    EXPECT_NEAR(rate, 0.8, 4.0 * std::sqrt(0.16 / (2.0 * scans)));
    // Shuffled: the order says nothing about identity.
    const int both = static_cast<int>(0.64 * scans);
    EXPECT_NEAR(static_cast<double>(carFirst) / both, 0.5, 0.03);

    std::mt19937_64 a(123), b(123), c(124);
    for (int i = 0; i < 20; ++i)
    {
        const DetectionScan sa = det.detect(0.1 * i, a), sb = det.detect(0.1 * i, b), sc = det.detect(0.1 * i, c);
        ASSERT_EQ(sa.detections.size(), sb.detections.size());
        for (std::size_t k = 0; k < sa.detections.size(); ++k)
            EXPECT_EQ(sa.detections[k].position, sb.detections[k].position);
        if (!sc.detections.empty() && !sa.detections.empty())
        {
            EXPECT_NE(sa.detections[0].position, sc.detections[0].position);
        }
    }
}

TEST(Detector, RangeAndOcclusion)
{
    DetectorConfig cfg;
    cfg.positionNoiseStd = 0.0;
    cfg.range = 12.0;
    Detector det({scripted("car", ObstacleShape::box(4.0, 1.8), {{{0.0, 0.0, 10.0}, {20.0, 40.0, 10.0}}})}, cfg);
    std::mt19937_64 rng(1);
    // Sensor at (0, 0): the car at (2t, 10) is within 12 m while |2t| <= sqrt(44).
    for (int i = 0; i <= 100; ++i)
    {
        const double t = 0.1 * i, x = 2.0 * t;
        const bool inRange = std::hypot(x, 10.0) <= 12.0;
        EXPECT_EQ(det.detect(t, rng).detections.size(), inRange ? 1u : 0u) << t;
    }
    // A wall between y = 4 and y = 6 for x in [-1, 1] hides the car while the sight line crosses it.
    det.setOccluders(
        {PolygonObstacle{{{-1.0, 4.0}, {1.0, 4.0}, {1.0, 6.0}, {-1.0, 6.0}}}, DiskObstacle{{6.0, 5.0}, 0.5}});
    EXPECT_TRUE(det.occluded({0.0, 0.0}, {0.0, 10.0}));
    EXPECT_TRUE(det.occluded({0.0, 0.0}, {12.0, 10.0}));  // through the disk at (6, 5)
    EXPECT_FALSE(det.occluded({0.0, 0.0}, {-6.0, 10.0})); // passes left of the wall
    EXPECT_EQ(det.detect(0.0, rng).detections.size(), 0u);
    EXPECT_EQ(det.detect(0.0, rng, Eigen::Vector2d(-5.0, 0.0)).detections.size(), 1u);
}

TEST(Detector, BadInputIsRejected)
{
    DetectorConfig cfg;
    cfg.missProbability = 1.5;
    EXPECT_THROW(Detector(twoObstacles(), cfg), std::invalid_argument);
    cfg = DetectorConfig();
    cfg.positionNoiseStd = -0.1;
    EXPECT_THROW(Detector(twoObstacles(), cfg), std::invalid_argument);
    cfg = DetectorConfig();
    EXPECT_THROW(Detector({MovingObstacle{"empty", ObstacleShape::disk(0.3), ScriptedTrajectory()}}, cfg),
                 std::invalid_argument);
    const Detector det(twoObstacles(), cfg);
    std::mt19937_64 rng(1);
    EXPECT_THROW(det.detect(NAN, rng), std::invalid_argument);
}
