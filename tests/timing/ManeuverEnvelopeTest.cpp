// maneuverRadius() against simulated manoeuvres: random turn-rate and acceleration sequences within the
// limits never end farther from the constant-velocity point than the bound, and the two manoeuvres the
// bound is built from come close to it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include <Eigen/Core>

#include "lastmile/timing/ConstantVelocityPrediction.h"
#include "lastmile/timing/ManeuverEnvelopePrediction.h"

namespace lastmile::timing
{
    namespace
    {
        /** Euler-integrated unicycle from the origin facing +x at \e v: controls drawn every 0.1 s. */
        Eigen::Vector2d simulateManeuver(double v, double tau, const ManeuverLimits &limits, std::mt19937_64 &rng)
        {
            std::uniform_real_distribution<double> unit(-1.0, 1.0);
            constexpr double DT = 1e-3;
            Eigen::Vector2d p(0.0, 0.0);
            double heading = 0.0, speed = v, w = 0.0, a = 0.0;
            const int steps = static_cast<int>(std::round(tau / DT));
            for (int i = 0; i < steps; ++i)
            {
                if (i % 100 == 0)
                {
                    // Mostly at the limits (where the farthest points are), sometimes in between.
                    w = limits.yawRate * (unit(rng) < 0.0 ? std::copysign(1.0, unit(rng)) : unit(rng));
                    a = limits.accel * (unit(rng) < 0.0 ? std::copysign(1.0, unit(rng)) : unit(rng));
                }
                p += DT * speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
                heading += DT * w;
                speed = std::max(0.0, speed + DT * a);
            }
            return p;
        }

        double distanceFromConstantVelocity(const Eigen::Vector2d &p, double v, double tau)
        {
            return (p - Eigen::Vector2d(v * tau, 0.0)).norm();
        }
    } // namespace

    TEST(ManeuverEnvelope, NoSimulatedManeuverEndsOutsideTheBound)
    {
        const ManeuverLimits car{0.6, 1.5, 10.0}, walker{3.0, 1.0, 10.0};
        std::mt19937_64 rng(7);
        int checked = 0;
        for (const ManeuverLimits &limits : {car, walker})
            for (double v : {0.0, 1.0, 3.0, 5.0})
                for (double tau : {0.5, 1.0, 2.0, 3.0})
                    for (int k = 0; k < 40; ++k, ++checked)
                    {
                        const Eigen::Vector2d p = simulateManeuver(v, tau, limits, rng);
                        // Euler error: under 1e-3 of the distance driven.
                        EXPECT_LE(distanceFromConstantVelocity(p, v, tau),
                                  maneuverRadius(v, tau, limits) + 1e-3 * (v + limits.accel * tau) * tau + 1e-9)
                            << "v " << v << " tau " << tau << " yaw rate " << limits.yawRate;
                    }
        EXPECT_EQ(checked, 2 * 4 * 4 * 40);
    }

    TEST(ManeuverEnvelope, AFullRateTurnComesCloseToTheBound)
    {
        // A constant-speed turn at the full rate: chord geometry, the bound within 4 % of it up to a
        // turn of 1 rad (the triangle inequality adds little while the heading changes little).
        const ManeuverLimits turnOnly{0.5, 0.0, 10.0};
        const double v = 3.0;
        for (double tau : {0.5, 1.0, 2.0})
        {
            const double phi = turnOnly.yawRate * tau, r = v / turnOnly.yawRate;
            const Eigen::Vector2d onArc(r * std::sin(phi), r * (1.0 - std::cos(phi)));
            const double actual = distanceFromConstantVelocity(onArc, v, tau);
            const double bound = maneuverRadius(v, tau, turnOnly);
            EXPECT_GE(bound, actual - 1e-12) << tau;
            EXPECT_LE(bound, 1.04 * actual) << tau;
        }
    }

    TEST(ManeuverEnvelope, StraightBrakingIsTheAccelerationTerm)
    {
        const ManeuverLimits brakeOnly{0.0, 2.0, 10.0};
        EXPECT_DOUBLE_EQ(maneuverRadius(4.0, 1.5, brakeOnly), 0.5 * 2.0 * 1.5 * 1.5);
        EXPECT_DOUBLE_EQ(maneuverRadius(4.0, 0.0, brakeOnly), 0.0);
    }

    TEST(ManeuverEnvelope, GrowthStopsAtTheHorizon)
    {
        const ManeuverLimits limits{0.5, 1.0, 2.0};
        EXPECT_DOUBLE_EQ(maneuverRadius(3.0, 5.0, limits), maneuverRadius(3.0, 2.0, limits));
        EXPECT_LT(maneuverRadius(3.0, 1.0, limits), maneuverRadius(3.0, 2.0, limits));
        EXPECT_DOUBLE_EQ(maneuverRadius(3.0, -1.0, limits), 0.0);
    }

    TEST(ManeuverEnvelope, PredictionAddsTheEnvelopeOfTheObservedSpeed)
    {
        const auto base = std::make_shared<ConstantVelocityPrediction>(
            ObstacleShape::box(4.5, 1.9), 10.0, Pose2{0.0, 0.0, 0.0}, Eigen::Vector2d(3.0, 4.0), 0.2, 0.1, 2.0);
        const ManeuverLimits limits{0.5, 1.0, 2.0};
        const ManeuverEnvelopePrediction p(base, 10.0, limits);
        EXPECT_NEAR(p.speed(), 5.0, 1e-12);
        EXPECT_DOUBLE_EQ(p.uncertaintyRadius(9.0), base->uncertaintyRadius(9.0)); // before the observation
        EXPECT_DOUBLE_EQ(p.uncertaintyRadius(11.5), base->uncertaintyRadius(11.5) + maneuverRadius(5.0, 1.5, limits));
        double last = 0.0;
        for (double t = 9.0; t < 15.0; t += 0.05)
        {
            EXPECT_GE(p.uncertaintyRadius(t), last) << t; // the interface's non-decreasing rule
            last = p.uncertaintyRadius(t);
        }
        EXPECT_EQ(p.poseAt(12.0).x, base->poseAt(12.0).x);
        EXPECT_TRUE(p.hasUncertainty());
        EXPECT_THROW(ManeuverEnvelopePrediction(base, 10.0, ManeuverLimits{-1.0, 0.0, 1.0}), std::invalid_argument);
        EXPECT_THROW(ManeuverEnvelopePrediction(nullptr, 10.0, limits), std::invalid_argument);
    }
} // namespace lastmile::timing
