#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

#include "ExactGeometry.h"
#include "RandomWorlds.h"

using namespace lastmile;

namespace
{
    /**
     * A linear-curvature curve kappa(s) = k0 + (k1 - k0) s / length from \e start, integrated in the test
     * itself: heading in closed form, position tabulated every 0.1 mm (midpoint rule on the exact heading)
     * and interpolated linearly.
     */
    class TestCurve
    {
    public:
        TestCurve(const Pose2 &start, double k0, double k1, double length)
            : start_(start), k0_(k0), rate_((k1 - k0) / length), length_(length)
        {
            const auto n = static_cast<std::size_t>(std::ceil(length / STEP));
            xy_.reserve(n + 1);
            Eigen::Vector2d p(start.x, start.y);
            xy_.push_back(p);
            for (std::size_t i = 0; i < n; ++i)
            {
                const double s0 = STEP * static_cast<double>(i), s1 = std::min(length, s0 + STEP);
                const double th = heading(0.5 * (s0 + s1));
                p += (s1 - s0) * Eigen::Vector2d(std::cos(th), std::sin(th));
                xy_.push_back(p);
            }
        }

        double length() const { return length_; }

        double heading(double s) const { return start_.theta + k0_ * s + 0.5 * rate_ * s * s; }

        Pose2 operator()(double s) const
        {
            s = std::clamp(s, 0.0, length_);
            const auto i = std::min(static_cast<std::size_t>(s / STEP), xy_.size() - 2);
            const double t = std::clamp((s - STEP * static_cast<double>(i)) / STEP, 0.0, 1.0);
            const Eigen::Vector2d p = (1.0 - t) * xy_[i] + t * xy_[i + 1];
            return {p.x(), p.y(), heading(s)};
        }

    private:
        static constexpr double STEP = 1e-4;
        Pose2 start_;
        double k0_, rate_, length_;
        std::vector<Eigen::Vector2d> xy_;
    };

    /** Smallest exact clearance of the footprint (no margin) along the curve, sampled every 1 mm. */
    double denseClearance(const TestCurve &curve, const CircleFootprint &fp, const Bounds &b,
                          const std::vector<StaticObstacle> &obstacles)
    {
        double worst = std::numeric_limits<double>::infinity();
        const int n = static_cast<int>(std::ceil(curve.length() / 1e-3));
        for (int i = 0; i <= n; ++i)
            worst = std::min(worst, test::footprintClearance(fp, curve(curve.length() * i / n), b, obstacles));
        return worst;
    }

    /** Small obstacles scattered close to the curve, so that near misses between samples are common. */
    std::vector<StaticObstacle> obstaclesNear(const TestCurve &curve, double footprintRadius, std::mt19937 &rng)
    {
        std::uniform_real_distribution<double> along(0.0, curve.length()), side(-1.0, 1.0), wideGap(-0.3, 0.4),
            narrowGap(-0.05, 0.08), small(0.0, 0.3);
        std::bernoulli_distribution narrow(0.5);
        std::uniform_int_distribution<int> count(1, 5);
        std::vector<StaticObstacle> obstacles;
        for (int k = count(rng); k > 0; --k)
        {
            const Pose2 p = curve(along(rng));
            const double lateral = (side(rng) < 0 ? -1.0 : 1.0);
            const double r = small(rng);
            // Centre at footprint radius + own radius + a gap beside the path, often within a few cm of touching.
            const double gap = narrow(rng) ? narrowGap(rng) : wideGap(rng);
            const double off = lateral * (footprintRadius + r + gap);
            const Eigen::Vector2d c(p.x - off * std::sin(p.theta), p.y + off * std::cos(p.theta));
            switch (k % 3)
            {
            case 0:
                obstacles.emplace_back(std::in_place_type<DiskObstacle>, DiskObstacle{c, r});
                break;
            case 1:
                obstacles.emplace_back(std::in_place_type<PointsObstacle>, PointsObstacle{0.0, {c}});
                break;
            default:
                obstacles.emplace_back(std::in_place_type<PolygonObstacle>,
                                       test::randomStarPolygon(rng, c, 0.05, r + 0.1, 5, k % 2 == 0));
            }
        }
        return obstacles;
    }
} // namespace

TEST(MotionCheck, SpacingFormula)
{
    const CollisionWorld car({0, 0, 10, 10}, {}, CircleFootprint(4.0, 1.8));
    const CollisionWorld ped({0, 0, 10, 10}, {}, CircleFootprint(0.6, 0.5));
    EXPECT_DOUBLE_EQ(car.motionCheckSpacing(0.05, 0.0), 0.1);
    EXPECT_DOUBLE_EQ(ped.motionCheckSpacing(0.05, 0.5), 0.1); // one circle at the reference point
    EXPECT_DOUBLE_EQ(car.motionCheckSpacing(0.05, 0.25), 0.1 / std::sqrt(1.0 + std::pow(4.0 / 3.0 * 0.25, 2)));
    // Tighter than the triangle-inequality bound 2 m / (1 + d kmax), never looser than 2 m / (1 + d kmax) allows.
    EXPECT_GT(car.motionCheckSpacing(0.05, 0.25), 0.1 / (1.0 + 4.0 / 3.0 * 0.25));
    EXPECT_THROW(car.motionCheckSpacing(0.0, 0.25), std::invalid_argument);
    EXPECT_THROW(car.motionCheckSpacing(0.05, -1.0), std::invalid_argument);
    EXPECT_THROW(car.motionCheckSpacing(NAN, 0.25), std::invalid_argument);
}

// The motion check's spacing rests on centreSpeedBound() (how fast a circle centre moves per unit arc
// length of the reference point) and its bounds margin on cornerSpeedBound(). Oracle: finite differences
// of the circle centres and the rectangle's corners along test curves with |kappa| <= kmax (integrated
// here): none moves faster than the bound, and the fastest comes within 0.1 % of it (the bound is
// tight, reached at |kappa| = kmax). Control: the bound with the circle offset or the car's size halved
// is exceeded.
TEST(MotionCheck, CentreAndCornerSpeedBoundsHoldOnCurvesAndAreTight)
{
    const double kmax = 0.25, h = 1e-3;
    for (const CircleFootprint &fp : {CircleFootprint(4.0, 1.8), CircleFootprint(0.6, 0.5)})
    {
        const CollisionWorld world({-50, -50, 50, 50}, {}, fp);
        const double centreBound = world.centreSpeedBound(kmax), cornerBound = world.cornerSpeedBound(kmax);
        std::mt19937 rng(4);
        std::uniform_real_distribution<double> k(-kmax, kmax), s(0.0, 4.99);
        double centreFastest = 0.0, cornerFastest = 0.0;
        for (int trial = 0; trial < 300; ++trial)
        {
            // Every tenth curve at the limit curvature, where the bounds are reached.
            const double k0 = trial % 10 == 0 ? (trial % 20 == 0 ? kmax : -kmax) : k(rng);
            const double k1 = trial % 10 == 0 ? k0 : k(rng);
            const TestCurve curve({0, 0, 0}, k0, k1, 5.0);
            const double s0 = s(rng);
            const Pose2 a = curve(s0), b = curve(s0 + h);
            const auto bodyPoint = [](const Pose2 &p, double along, double across)
            {
                return Eigen::Vector2d(p.x + along * std::cos(p.theta) - across * std::sin(p.theta),
                                       p.y + along * std::sin(p.theta) + across * std::cos(p.theta));
            };
            for (const double d : fp.offsets())
                centreFastest = std::max(centreFastest, (bodyPoint(b, d, 0.0) - bodyPoint(a, d, 0.0)).norm() / h);
            for (const double along : {-0.5 * fp.length(), 0.5 * fp.length()})
                for (const double across : {-0.5 * fp.width(), 0.5 * fp.width()})
                    cornerFastest =
                        std::max(cornerFastest, (bodyPoint(b, along, across) - bodyPoint(a, along, across)).norm() / h);
        }
        SCOPED_TRACE("footprint " + std::to_string(fp.length()) + " x " + std::to_string(fp.width()));
        EXPECT_LE(centreFastest, centreBound * (1.0 + 1e-5));
        EXPECT_GE(centreFastest, centreBound * (1.0 - 1e-3));
        EXPECT_LE(cornerFastest, cornerBound * (1.0 + 1e-5));
        EXPECT_GE(cornerFastest, cornerBound * (1.0 - 1e-3));
        if (fp.maxAbsOffset() > 0.0) // one circle at the reference point moves at 1 whatever the curvature
        {
            EXPECT_GT(centreFastest, std::hypot(1.0, 0.5 * fp.maxAbsOffset() * kmax) * (1.0 + 1e-3));
        }
        EXPECT_GT(cornerFastest, std::hypot(1.0 + 0.25 * fp.width() * kmax, 0.25 * fp.length() * kmax) * (1.0 + 1e-3));
    }
}

TEST(MotionCheck, FreeVerdictIsNeverWrongOnRandomCurves)
{
    const double kmax = 0.25;
    int free = 0, closePasses = 0, rejected = 0, naiveMissed = 0;
    for (unsigned seed = 0; seed < 1000; ++seed)
    {
        std::mt19937 rng(seed);
        const CircleFootprint fp = seed % 4 == 3 ? CircleFootprint(0.6, 0.5) : CircleFootprint(4.0, 1.8);
        std::uniform_real_distribution<double> k(-kmax, kmax), len(0.3, 4.0), th(-M_PI, M_PI);
        const TestCurve curve({0.0, 0.0, th(rng)}, k(rng), k(rng), len(rng));
        const auto obstacles = obstaclesNear(curve, fp.radius(), rng);
        const Bounds b{-30, -30, 30, 30};
        const CollisionWorld world(b, obstacles, fp);
        const bool verdict = world.isMotionValid(curve, curve.length(), kmax);
        const double dense = denseClearance(curve, fp, b, obstacles);
        if (verdict)
        {
            ASSERT_GT(dense, 0.0) << "seed " << seed << ": the motion check missed a collision";
            ++free;
            closePasses += dense < 0.1;
        }
        else
        {
            // Complete above the margin (the bounds are far): every sample passes at the margin.
            ASSERT_LT(dense, CollisionWorld::DEFAULT_MOTION_MARGIN + 1e-3)
                << "seed " << seed << ": a motion clear by more than the margin was rejected";
            ++rejected;
        }
        // Control: plain checks every 0.5 m do miss collisions in these worlds.
        bool naive = true;
        for (double s = 0.0; s <= curve.length(); s += 0.5)
            naive = naive && world.isValid(curve(s));
        naive = naive && world.isValid(curve(curve.length()));
        naiveMissed += naive && dense < -1e-6;
    }
    RecordProperty("accepted", free);
    RecordProperty("rejected", rejected);
    RecordProperty("accepted_within_10cm", closePasses);
    RecordProperty("naive_missed", naiveMissed);
    EXPECT_GT(free, 150);
    EXPECT_GT(rejected, 150);
    EXPECT_GT(closePasses, 20); // motions accepted although they pass within 10 cm
    EXPECT_GT(naiveMissed, 10);
}

TEST(MotionCheck, NoRectangleCornerLeavesTheBoundsBetweenSamples)
{
    // The bounds edge x = xmax is put at the rectangle's farthest reach along the curve (found by
    // sampling every 1 mm) plus a gap: up to 0.1 mm out in half the cases, up to 15 cm clear in the others.
    const double kmax = 0.25, margin = CollisionWorld::DEFAULT_MOTION_MARGIN;
    int free = 0, closePasses = 0, rejected = 0, samplesAloneMissed = 0;
    for (unsigned seed = 0; seed < 1000; ++seed)
    {
        std::mt19937 rng(seed);
        const CircleFootprint fp = seed % 4 == 3 ? CircleFootprint(0.6, 0.5) : CircleFootprint(4.0, 1.8);
        std::uniform_real_distribution<double> k(-kmax, kmax), len(0.3, 4.0), th(-M_PI, M_PI), out(-1e-4, 0.0),
            clear(0.0, 0.15);
        const TestCurve curve({0.0, 0.0, th(rng)}, k(rng), k(rng), len(rng));
        const double reach = 30.0 - denseClearance(curve, fp, {-1e3, -1e3, 30, 1e3}, {}); // x = 30 is nearest
        ASSERT_LT(reach, 10.0);
        const Bounds b{-30, -30, reach + (seed % 2 ? out(rng) : clear(rng)), 30};
        const CollisionWorld world(b, {}, fp);
        const bool verdict = world.isMotionValid(curve, curve.length(), kmax, margin);
        const double dense = denseClearance(curve, fp, b, {});
        if (verdict)
        {
            ASSERT_GE(dense, 0.0) << "seed " << seed << ": the motion check let a corner out of the bounds";
            ++free;
            closePasses += dense < 0.1;
        }
        else
            ++rejected;
        // Control: samples at the spacing the check uses in open space (two covers of a 0.5 m inflation),
        // checked without keeping the rectangle inside by the corner margin, miss corners that leave the
        // bounds between two samples.
        const double n = std::ceil(curve.length() / world.motionCheckSpacing(0.5, kmax));
        bool samplesAlone = true;
        for (int i = 0; i <= static_cast<int>(n); ++i)
            samplesAlone = samplesAlone && world.isValid(curve(curve.length() * i / n));
        samplesAloneMissed += samplesAlone && dense < 0.0;
    }
    RecordProperty("accepted", free);
    RecordProperty("rejected", rejected);
    RecordProperty("accepted_within_10cm", closePasses);
    RecordProperty("samples_alone_missed", samplesAloneMissed);
    EXPECT_GT(free, 200);
    EXPECT_GT(rejected, 500);
    EXPECT_GT(closePasses, 100); // accepted although a corner passes within 10 cm of the edge
    EXPECT_GT(samplesAloneMissed, 10);
}

TEST(MotionCheck, ObstacleBetweenSamplesIsCaught)
{
    // A point obstacle just inside the circle's sweep, midway between two samples of a straight motion.
    const CircleFootprint fp(0.6, 0.5);
    const double m = 0.05, spacing = 2.0 * m;
    const double r = fp.radius();
    const Pose2 start{0.0, 0.0, 0.0};
    auto straight = [&](double s) { return Pose2{start.x + s, start.y, 0.0}; };
    for (int k = 0; k < 20; ++k)
    {
        const double x = spacing * (k + 0.5) + 0.001 * k;
        const CollisionWorld world({-10, -10, 10, 10}, {PointsObstacle{0.0, {{x, r - 1e-4}}}}, fp);
        EXPECT_FALSE(world.isMotionValid(straight, 3.0, 0.0, m)) << x;
    }
    // And passes when the obstacle is a margin and a bit away.
    const CollisionWorld far({-10, -10, 10, 10}, {PointsObstacle{0.0, {{1.55, r + m + 1e-3}}}}, fp);
    EXPECT_TRUE(far.isMotionValid(straight, 3.0, 0.0, m));
}

TEST(MotionCheck, SamplesAreFewInOpenSpaceAndDenseOnlyNearObstacles)
{
    // A 3 m straight motion of the car: in open space the ends and three midpoints (covers of 0.5 m / L
    // meet); beside a wall 1.5 cm from its circles (above the 1 cm margin) it is accepted with samples at
    // about the margin's uniform spacing, never more than twice as many; 0.5 cm from it, rejected.
    const CircleFootprint fp(4.0, 1.8);
    const double r = fp.radius(), m = CollisionWorld::DEFAULT_MOTION_MARGIN;
    int calls = 0;
    auto straight = [&](double s)
    {
        ++calls;
        return Pose2{s, 0.0, 0.0};
    };
    const CollisionWorld open({-20, -20, 20, 20}, {}, fp);
    EXPECT_TRUE(open.isMotionValid(straight, 3.0, 0.0));
    EXPECT_EQ(calls, 5);

    const double uniformSamples = std::ceil(3.0 / open.motionCheckSpacing(m, 0.0)) + 1.0;
    for (double gap : {0.015, 0.005})
    {
        // A wall of points 1 cm apart along y = r + gap, beyond both ends of the motion.
        PointsObstacle wall{0.0, {}};
        for (double x = -4.0; x <= 7.0; x += 0.01)
            wall.points.emplace_back(x, r + gap);
        const CollisionWorld world({-20, -20, 20, 20}, {wall}, fp);
        calls = 0;
        const bool verdict = world.isMotionValid(straight, 3.0, 0.0);
        EXPECT_EQ(verdict, gap > m) << gap;
        if (verdict)
        {
            EXPECT_GT(calls, 0.5 * uniformSamples) << gap;
            EXPECT_LE(calls, 2.0 * uniformSamples) << gap;
        }
    }
}

TEST(MotionCheck, ZeroLengthAndBadInput)
{
    const CollisionWorld world({-10, -10, 10, 10}, {DiskObstacle{Eigen::Vector2d(5, 0), 1.0}}, CircleFootprint(4, 1.8));
    auto straight = [](double s) { return Pose2{s, 0.0, 0.0}; };
    EXPECT_TRUE(world.isMotionValid(straight, 0.0, 0.25));
    EXPECT_FALSE(world.isMotionValid(straight, 5.0, 0.25));
    EXPECT_THROW(world.isMotionValid(straight, -1.0, 0.25), std::invalid_argument);
    EXPECT_THROW(world.isMotionValid(straight, NAN, 0.25), std::invalid_argument);
    EXPECT_THROW(world.isMotionValid(straight, 1.0, 0.25, 0.0), std::invalid_argument);
    // s is not arc length (twice as fast), or the curve turns faster than maxCurvature.
    auto fast = [](double s) { return Pose2{-5.0 + 2.0 * s, 0.0, 0.0}; };
    EXPECT_THROW(world.isMotionValid(fast, 1.0, 0.25), std::invalid_argument);
    auto turning = [](double s) { return Pose2{-5.0 + std::sin(s), 1.0 - std::cos(s), s}; };
    EXPECT_THROW(world.isMotionValid(turning, 1.0, 0.25), std::invalid_argument);
    EXPECT_NO_THROW(world.isMotionValid(turning, 1.0, 1.0));
    auto broken = [](double s) { return Pose2{s > 0.5 ? NAN : s, 0.0, 0.0}; };
    EXPECT_FALSE(world.isMotionValid(broken, 1.0, 0.25));
}
