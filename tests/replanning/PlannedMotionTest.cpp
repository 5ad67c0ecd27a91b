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

    /** Forward 10 m along x (two 5 m segments), then backwards 10 m to the start (two reversed ones). */
    std::vector<CurveSegment> outAndBackPath()
    {
        std::vector<CurveSegment> segs;
        for (int i = 0; i < 4; ++i)
        {
            CurveSegment seg;
            seg.start.pose = {i < 2 ? 5.0 * i : 10.0 - 5.0 * (i - 2), 0.0, 0.0};
            seg.start.s = 5.0 * i;
            seg.start.reverse = i >= 2;
            seg.curve = CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 5.0);
            segs.push_back(seg);
        }
        return segs;
    }
} // namespace

// A path with a cusp: forward 10 m, then back 10 m. The motion is a triangle profile each way at
// 1 m/s^2 with a 0.5 s stop at the cusp (knots: distance driven and its rate). Closed forms: forward
// v = +t then 2 sqrt(10) - t, x = s; backwards v = -(t - T) then -(2 sqrt(10) - (t - T)), x = 20 - s,
// a = dv/dt signed. Control: the same knots on the forward-only straight path give v >= 0 throughout.
TEST(PlannedMotion, SpeedAndAccelerationAreSignedByTheStretch)
{
    const double h = std::sqrt(10.0), rest = 2.0 * h, back = rest + 0.5;
    const std::vector<MotionKnot> knots{{0.0, 0.0, 0.0},   {h, 5.0, h},         {rest, 10.0, 0.0},
                                        {back, 10.0, 0.0}, {back + h, 15.0, h}, {back + rest, 20.0, 0.0}};
    const PlannedMotion m(outAndBackPath(), knots);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, back + rest);
    for (int k = 0; k < 300; ++k)
    {
        const double t = u(rng);
        const CarState c = m.stateAt(t);
        const bool backwards = t > back;
        const double tau = backwards ? t - back : t;
        const double speed = t > rest && t <= back ? 0.0 : (tau < h ? tau : rest - tau);
        const double s =
            t > rest && t <= back
                ? 10.0
                : (backwards ? 10.0 : 0.0) + (tau < h ? 0.5 * tau * tau : 10.0 - 0.5 * (rest - tau) * (rest - tau));
        EXPECT_NEAR(c.pathS, s, 1e-9) << "t = " << t;
        EXPECT_NEAR(c.v, backwards ? -speed : speed, 1e-9) << "t = " << t;
        EXPECT_NEAR(c.pose.x, s <= 10.0 ? s : 20.0 - s, 1e-9) << "t = " << t;
        if (t < rest || t > back)
        {
            EXPECT_NEAR(c.a, (tau < h ? 1.0 : -1.0) * (backwards ? -1.0 : 1.0), 1e-7) << "t = " << t;
        }
    }
    // At the knot that starts the backwards drive the car stands and accelerates backwards.
    EXPECT_EQ(m.stateAt(back).v, 0.0);
    EXPECT_NEAR(m.stateAt(back).a, -1.0, 1e-7);
    const PlannedMotion forwardOnly(straightPath(), knots);
    for (double t = 0.0; t <= back + rest; t += 0.05)
        EXPECT_GE(forwardOnly.stateAt(t).v, 0.0);
}

// Braking stops at the next cusp at the latest, and brakes a reversing car towards 0 with the same
// deceleration. Closed forms: forward from s = 8 at 3 m/s (4.5 m to stop) ends at the cusp s = 10;
// backwards from s = 12 at -2 m/s stops at s = 14 (x = 6) after 2 s, v = -1 at 1 s.
TEST(PlannedMotion, BrakingStopsAtTheCuspAndFromReversing)
{
    const PlannedMotion path(outAndBackPath(), {{0.0, 0.0, 0.0}});
    EXPECT_EQ(reversedAt(path.segments(), 9.99), false);
    EXPECT_EQ(reversedAt(path.segments(), 10.0), true);
    EXPECT_DOUBLE_EQ(nextCuspOrEnd(path.segments(), 3.0), 10.0);
    EXPECT_DOUBLE_EQ(nextCuspOrEnd(path.segments(), 12.0), 20.0);

    CarState forward;
    forward.pathS = 8.0;
    forward.v = 3.0;
    EXPECT_DOUBLE_EQ(path.braking(forward, 1.0).stateAt(10.0).pathS, 10.0);

    CarState backing;
    backing.t = 1.0;
    backing.pathS = 12.0;
    backing.v = -2.0;
    const PlannedMotion stop = path.braking(backing, 1.0);
    EXPECT_NEAR(stop.stateAt(2.0).v, -1.0, 1e-9);
    EXPECT_NEAR(stop.stateAt(2.0).a, 1.0, 1e-7);
    EXPECT_NEAR(stop.stateAt(2.0).pathS, 13.5, 1e-9);
    EXPECT_NEAR(stop.stateAt(5.0).pathS, 14.0, 1e-9);
    EXPECT_NEAR(stop.stateAt(5.0).pose.x, 6.0, 1e-9);
    EXPECT_EQ(stop.stateAt(5.0).v, 0.0);
}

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

TEST(CappedPrediction, MaxRadiusBoundsTheRadius)
{
    ObstacleShape disk;
    disk.radius = 0.4;
    const auto base = std::make_shared<timing::ConstantVelocityPrediction>(disk, 2.0, Pose2{1.0, 2.0, 0.0},
                                                                           Eigen::Vector2d(1.0, 0.0), 0.2, 0.4, 2.5);
    const CappedPrediction held(base, 2.0 + 3.0, 0.3, 0.6);
    for (double t = 2.0; t < 20.0; t += 0.05)
        EXPECT_NEAR(held.uncertaintyRadius(t),
                    std::min(std::min(base->uncertaintyRadius(t), base->uncertaintyRadius(5.0)) + 0.3, 0.6), 1e-12);
    EXPECT_FALSE(CappedPrediction(base, 5.0, 0.3, 0.0).hasUncertainty());
    EXPECT_THROW(CappedPrediction(base, 5.0, 0.3, -0.1), std::invalid_argument);
    EXPECT_THROW(CappedPrediction(base, 5.0, 0.3, std::nan("")), std::invalid_argument);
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
    c = ReplanningConfig();
    c.standingReleaseDistance = -0.1;
    EXPECT_NE(c.validate().find("standingReleaseDistance"), std::string::npos);
    c = ReplanningConfig();
    c.standingUncertaintyCapTime = -0.1;
    EXPECT_NE(c.validate().find("standingUncertaintyCapTime"), std::string::npos);
    c = ReplanningConfig();
    c.standingUrgentReplans = -1;
    EXPECT_NE(c.validate().find("standingUrgentReplans"), std::string::npos);
}
