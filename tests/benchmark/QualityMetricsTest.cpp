// bench_path_quality's path figures and its dense footprint check against closed forms.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "QualityMetrics.h"

using lastmile::bench::PathSample;

namespace
{
    /** Samples 5 cm apart of a path with curvature \e kappa(s) over [0, length] (poses integrated exactly enough). */
    template <class F>
    std::vector<PathSample> curvatureProfile(double length, F kappa)
    {
        std::vector<PathSample> out;
        lastmile::Pose2 pose{0.0, 0.0, 0.0};
        const int n = static_cast<int>(std::round(length / 0.05));
        for (int i = 0; i <= n; ++i)
        {
            const double s = length * i / n;
            if (i > 0)
            {
                const double ds = s - out.back().s;
                pose.theta += kappa(s - 0.5 * ds) * ds;
                pose.x += ds * std::cos(pose.theta);
                pose.y += ds * std::sin(pose.theta);
            }
            out.push_back({pose, kappa(s), 1, s});
        }
        return out;
    }

    /** A straight drive from (0, 0, 0) to (10, 0, 0) in a 20 m x 10 m world with that goal. */
    lastmile::Scenario straightWorld()
    {
        lastmile::Scenario sc;
        sc.bounds = {-5.0, -5.0, 15.0, 5.0};
        sc.start.pose = {0.0, 0.0, 0.0};
        sc.goal.pose = {10.0, 0.0, 0.0};
        return sc;
    }

    void addDisk(lastmile::Scenario &sc, double x, double y, double r)
    {
        lastmile::DiskObstacle d;
        d.centre = {x, y};
        d.radius = r;
        sc.staticObstacles.emplace_back(d);
    }
} // namespace

TEST(QualityMetrics, WigglesOfASinusoidAreItsSignChangesBeyondTheThreshold)
{
    // kappa = A sin(2 pi s / 10) over 5 periods: 10 excursions of alternating sign, 9 changes.
    const auto strong = curvatureProfile(50.0, [](double s) { return 0.05 * std::sin(2.0 * M_PI * s / 10.0); });
    EXPECT_EQ(lastmile::bench::curvatureWiggles(strong), 9);
    EXPECT_NEAR(lastmile::bench::wigglesPer100m(strong), 18.0, 1e-9);
    // Control: the same shape within the threshold is no wiggle at all.
    const auto weak = curvatureProfile(50.0, [](double s) { return 0.02 * std::sin(2.0 * M_PI * s / 10.0); });
    EXPECT_EQ(lastmile::bench::curvatureWiggles(weak), 0);
    EXPECT_EQ(lastmile::bench::wigglesPer100m(weak), 0.0);
}

TEST(QualityMetrics, AStraightBetweenTurnsNeitherAddsNorHidesAWiggle)
{
    const auto turn = [](double sign) { return [sign](double s) { return s < 10.0 || s > 20.0 ? sign * 0.1 : 0.0; }; };
    // Left, straight, left: no change of side.
    EXPECT_EQ(lastmile::bench::curvatureWiggles(curvatureProfile(30.0, turn(1.0))), 0);
    // Left, straight, right: one.
    const auto leftRight = curvatureProfile(30.0, [](double s) { return s < 10.0 ? 0.1 : s > 20.0 ? -0.1 : 0.0; });
    EXPECT_EQ(lastmile::bench::curvatureWiggles(leftRight), 1);
}

TEST(QualityMetrics, JumpsAndRateOfARampAndOfAStep)
{
    // A ramp at 0.15 1/m^2 up to 0.25: no jump, rate 0.15.
    const auto ramp = curvatureProfile(4.0, [](double s) { return std::min(0.25, 0.15 * s); });
    EXPECT_EQ(lastmile::bench::curvatureJumps(ramp), 0);
    EXPECT_NEAR(lastmile::bench::maxCurvatureRate(ramp), 0.15, 1e-9);
    // A step 0 -> 0.25 between samples 5 cm apart: one jump, rate 5.
    const auto step = curvatureProfile(4.0, [](double s) { return s > 2.0 ? 0.25 : 0.0; });
    EXPECT_EQ(lastmile::bench::curvatureJumps(step), 1);
    EXPECT_NEAR(lastmile::bench::maxCurvatureRate(step), 0.25 / 0.05, 1e-6);
    // A join emitted on both sides at one arc length (as the Dubins sampler does): infinite rate.
    std::vector<PathSample> join{{{0, 0, 0}, 0.0, 1, 0.0}, {{0, 0, 0}, 0.25, 1, 0.0}, {{0.05, 0, 0}, 0.25, 1, 0.05}};
    EXPECT_EQ(lastmile::bench::curvatureJumps(join), 1);
    EXPECT_EQ(lastmile::bench::maxCurvatureRate(join), std::numeric_limits<double>::infinity());
}

TEST(QualityMetrics, DenseCheckUsesTheExactRectangle)
{
    const auto path = curvatureProfile(10.0, [](double) { return 0.0; });
    lastmile::Scenario sc = straightWorld();
    EXPECT_EQ(lastmile::bench::firstFootprintViolation(sc, path), "");
    // A 1 cm disk 0.89 m off the centre line is inside the 1.8 m wide car; 0.92 m is outside it
    // (though inside the covering circles, which are wider than the car).
    lastmile::Scenario grazed = sc;
    addDisk(grazed, 5.0, 0.92, 0.01);
    EXPECT_EQ(lastmile::bench::firstFootprintViolation(grazed, path), "");
    lastmile::Scenario hit = sc;
    addDisk(hit, 5.0, 0.89, 0.01);
    EXPECT_NE(lastmile::bench::firstFootprintViolation(hit, path).find("collision"), std::string::npos);
}

TEST(QualityMetrics, DenseCheckRejectsSparseSamplesBoundsAndWrongEnds)
{
    const auto path = curvatureProfile(10.0, [](double) { return 0.0; });
    const lastmile::Scenario sc = straightWorld();
    std::vector<PathSample> sparse;
    for (std::size_t i = 0; i < path.size(); i += 2)
        sparse.push_back(path[i]);
    EXPECT_NE(lastmile::bench::firstFootprintViolation(sc, sparse).find("apart"), std::string::npos);
    lastmile::Scenario narrow = sc;
    narrow.bounds.ymax = 0.85;
    EXPECT_NE(lastmile::bench::firstFootprintViolation(narrow, path).find("bounds"), std::string::npos);
    lastmile::Scenario farGoal = sc;
    farGoal.goal.pose.x = 11.0;
    EXPECT_NE(lastmile::bench::firstFootprintViolation(farGoal, path).find("goal"), std::string::npos);
    lastmile::Scenario otherStart = sc;
    otherStart.start.pose.theta = 0.2;
    EXPECT_NE(lastmile::bench::firstFootprintViolation(otherStart, path).find("start"), std::string::npos);
    EXPECT_EQ(lastmile::bench::firstFootprintViolation(sc, {}), "empty path");
}
