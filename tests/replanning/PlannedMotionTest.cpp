// PlannedMotion (the car's exact execution) and CappedPrediction against closed forms.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lastmile/replanning/CappedPrediction.h"
#include "lastmile/replanning/PlannedMotion.h"
#include "lastmile/replanning/ReplanningConfig.h"
#include "lastmile/timing/ConstantVelocityPrediction.h"

using namespace lastmile;
using namespace lastmile::replanning;

namespace
{
    /** A straight 30 m path made of one zero-curvature curve per 5 m. */
    std::vector<CurveSegment> straightPath()
    {
        std::vector<CurveSegment> segs;
        for (int i = 0; i < 6; ++i)
        {
            CurveSegment seg;
            seg.start.pose = {5.0 * i, 0.0, 0.0};
            seg.start.s = 5.0 * i;
            seg.curve = CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 5.0);
            segs.push_back(seg);
        }
        return segs;
    }
} // namespace

TEST(PlannedMotion, HermiteKnotsReproduceConstantAccelerationExactly)
{
    // s = v0 t + a t^2 / 2 is a cubic (a quadratic), so Hermite pieces between knots reproduce it.
    const double v0 = 0.5, acc = 0.4;
    std::vector<MotionKnot> knots;
    for (int k = 0; k <= 50; ++k)
    {
        const double t = 0.1 * k + 0.037 * (k % 3); // uneven spacing
        knots.push_back({t, v0 * t + 0.5 * acc * t * t, v0 + acc * t});
    }
    const PlannedMotion m(straightPath(), knots);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, knots.back().t);
    for (int i = 0; i < 500; ++i)
    {
        const double t = u(rng);
        const CarState s = m.stateAt(t);
        EXPECT_NEAR(s.pathS, v0 * t + 0.5 * acc * t * t, 1e-9);
        EXPECT_NEAR(s.v, v0 + acc * t, 1e-9);
        EXPECT_NEAR(s.a, acc, 1e-7);
        EXPECT_NEAR(s.pose.x, s.pathS, 1e-6); // the straight path along +x
        EXPECT_NEAR(s.pose.y, 0.0, 1e-9);
    }
    // At a knot's time (the first included) the state carries the acceleration driven from then on.
    for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    {
        const CarState s = m.stateAt(knots[k].t);
        EXPECT_NEAR(s.v, knots[k].v, 1e-12) << "knot " << k;
        EXPECT_NEAR(s.a, acc, 1e-7) << "knot " << k;
    }
    // After the last knot the car stands where it ended.
    const CarState after = m.stateAt(knots.back().t + 5.0);
    EXPECT_DOUBLE_EQ(after.pathS, knots.back().s);
    EXPECT_EQ(after.v, 0.0);
}

TEST(PlannedMotion, BrakingStopsAfterTheClosedFormDistance)
{
    for (double v : {0.0, 0.3, 1.0, 2.2, 3.0})
        for (double decel : {0.5, 1.0})
        {
            const PlannedMotion cruise(straightPath(), {{0.0, 0.0, v}, {2.0, 2.0 * v, v}});
            CarState at = cruise.stateAt(1.0);
            at.t = 1.0;
            const PlannedMotion brake = cruise.braking(at, decel);
            const double tStop = v / decel;
            EXPECT_NEAR(brake.endTime(), 1.0 + tStop, 1e-12);
            EXPECT_NEAR(brake.stateAt(1.0 + tStop + 1.0).pathS, at.pathS + v * v / (2 * decel), 1e-9);
            for (double tau = 0.0; tau < tStop; tau += 0.013)
            {
                const CarState s = brake.stateAt(1.0 + tau);
                EXPECT_NEAR(s.v, v - decel * tau, 1e-9);
                EXPECT_NEAR(s.a, -decel, 1e-7) << "v " << v << " tau " << tau; // from the first instant on
                EXPECT_NEAR(s.pathS, at.pathS + v * tau - 0.5 * decel * tau * tau, 1e-9);
            }
        }
}

TEST(CappedPrediction, RadiusIsNonDecreasingCappedAndInflated)
{
    ObstacleShape disk;
    disk.radius = 0.4;
    const auto base = std::make_shared<timing::ConstantVelocityPrediction>(disk, 2.0, Pose2{1.0, 2.0, 0.0},
                                                                           Eigen::Vector2d(1.0, 0.0), 0.2, 0.4, 2.5);
    const CappedPrediction capped(base, 2.0 + 3.0, 0.3);
    double last = 0.0;
    for (double t = 2.0; t < 20.0; t += 0.05)
    {
        const double r = capped.uncertaintyRadius(t);
        EXPECT_GE(r, last);
        EXPECT_NEAR(r, std::min(base->uncertaintyRadius(t), base->uncertaintyRadius(5.0)) + 0.3, 1e-12);
        last = r;
        EXPECT_DOUBLE_EQ(capped.poseAt(t).x, base->poseAt(t).x);
    }
    EXPECT_TRUE(capped.hasUncertainty());
}

TEST(ReplanningConfig, DefaultsAreValidAndBadValuesAreNamed)
{
    EXPECT_EQ(ReplanningConfig().validate(), "");
    ReplanningConfig c;
    c.cycle = std::nan("");
    EXPECT_NE(c.validate().find("cycle"), std::string::npos);
    c = ReplanningConfig();
    c.tracker.measurementStd = 0.0;
    EXPECT_NE(c.validate().find("measurementStd"), std::string::npos);
    c = ReplanningConfig();
    c.tracker.standingReleaseSpeed = 0.1; // below standingSpeed: a stopped track would never be released
    EXPECT_NE(c.validate().find("standingReleaseSpeed"), std::string::npos);
}
