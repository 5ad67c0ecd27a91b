// Inputs the timing API once mishandled: each test fails on the code before its fix.
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TimingTestSupport.h"
#include "lastmile/timing/TimingPlanner.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

    /** A caller's own prediction, standing at (x, 0), with one thing broken on request. */
    class BrokenPrediction : public ObstaclePrediction
    {
    public:
        enum class Fault
        {
            None,
            NaNRadius,
            NaNUncertainty,
            NoSegments,
            NaNPose,
            ThrowingShape
        };
        BrokenPrediction(double x, Fault fault) : x_(x), fault_(fault)
        {
            shape_ = ObstacleShape::disk(fault == Fault::NaNRadius ? NaN : 0.8);
        }
        const ObstacleShape &shape() const override
        {
            if (fault_ == Fault::ThrowingShape)
                throw std::invalid_argument("box size must be positive");
            return shape_;
        }
        std::vector<MotionSegment> segments(double ta, double tb) const override
        {
            if (fault_ == Fault::NoSegments)
                return {};
            const Pose2 p{fault_ == Fault::NaNPose ? NaN : x_, 0.0, 0.0};
            return {MotionSegment{ta, tb, p, p}};
        }
        Pose2 poseAt(double) const override { return {x_, 0.0, 0.0}; }
        double uncertaintyRadius(double) const override { return fault_ == Fault::NaNUncertainty ? NaN : 0.0; }
        bool hasUncertainty() const override { return fault_ == Fault::NaNUncertainty; }

    private:
        double x_;
        Fault fault_;
        ObstacleShape shape_;
    };

    void expectWithinLimits(const TimingResult &r, const VehicleParams &car)
    {
        ASSERT_FALSE(r.trajectory.empty());
        for (const TrajectorySample &row : r.trajectory)
        {
            EXPECT_LE(row.v, car.maxSpeed * (1.0 + 1e-9));
            EXPECT_GE(row.v, 0.0);
            EXPECT_LE(std::abs(row.a), car.maxAccel * (1.0 + 1e-9));
        }
    }
} // namespace

// A car cruising at max speed is the common replanning case: it was "no safe timing" on a free path
// (the search compared the given start speed with the margin-shrunk limit).
TEST(TimingInputChecks, StartAtMaxSpeedIsTimed)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    const GeometricPath path = straightPath(41, 1.0);
    for (const double fraction : {1.0, 1.0 - 1e-7, 1.0 - 1e-5})
    {
        StartMotion start;
        start.speed = car.maxSpeed * fraction;
        const TimingResult r = planner.plan(path, start, {});
        ASSERT_TRUE(r.status == TimingStatus::Optimal || r.status == TimingStatus::FeasibleFallback)
            << "start speed " << start.speed << ": " << r.message;
        EXPECT_EQ(r.trajectory.front().v, start.speed);
        expectWithinLimits(r, car);
    }
}

// Arc lengths that disagree with the node positions were accepted and timed at speeds the car does not
// drive (nodes 10 m apart with s steps of 1 m: 15.9 m/s between rows at vmax 3).
TEST(TimingInputChecks, ArcLengthsMustFitTheNodePositions)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    GeometricPath shortArcs = straightPath(5, 10.0);
    for (std::size_t i = 0; i < shortArcs.size(); ++i)
        shortArcs[i].s = static_cast<double>(i);
    const TimingResult a = planner.plan(shortArcs, {}, {});
    EXPECT_EQ(a.status, TimingStatus::InvalidInput);
    EXPECT_NE(a.message.find("segment 0"), std::string::npos) << a.message;
    // Longer than any curve with |kappa| <= kmax between nodes 1 m apart could be.
    GeometricPath longArcs = straightPath(5, 1.0);
    for (std::size_t i = 0; i < longArcs.size(); ++i)
        longArcs[i].s = 5.0 * static_cast<double>(i);
    EXPECT_EQ(planner.plan(longArcs, {}, {}).status, TimingStatus::InvalidInput);
    // A circular arc of the maximum curvature, sampled with its true arc lengths, fits.
    GeometricPath arc;
    const double k = car.maxCurvature;
    for (int i = 0; i <= 20; ++i)
    {
        const double s = 0.5 * i;
        PathNode n;
        n.pose = {std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s};
        n.kappa = k;
        n.s = s;
        arc.push_back(n);
    }
    const TimingResult c = planner.plan(arc, {}, {});
    EXPECT_TRUE(c.status == TimingStatus::Optimal || c.status == TimingStatus::FeasibleFallback) << c.message;
}

// An empty penalty list crashed (SIGSEGV in timingCost); other nonsensical options are reported too.
TEST(TimingInputChecks, BadSolverOptionsAreInvalidInput)
{
    const VehicleParams car = testVehicle();
    const GeometricPath path = straightPath(10, 1.0);
    const auto statusWith = [&](const TimingOptions &o) { return TimingPlanner(car, o).plan(path, {}, {}).status; };
    TimingOptions o;
    o.optimizer.initialPenalties.clear();
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.optimizer.initialPenalties = {3.0, NaN};
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.optimizer.limitMargin = NaN;
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.search.limitMargin = -0.01;
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.optimizer.feasibilityTolerance = -1.0;
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.optimizer.gradientTolerance = NaN;
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o = TimingOptions();
    o.search.speedLevels = 2; // gave "no safe timing" on a free path
    EXPECT_EQ(statusWith(o), TimingStatus::InvalidInput);
    o.search.speedLevels = 3;
    EXPECT_NE(statusWith(o), TimingStatus::InvalidInput);
}

// An unbounded curvature bound or a path too long for the sweep resolution ran for minutes and took
// gigabytes (a covering circle per 0.2 m / (1 + offset * kappa)); they are reported instead.
TEST(TimingInputChecks, CurvatureBoundAndSweepSizeAreBounded)
{
    VehicleParams car = testVehicle();
    const GeometricPath path = straightPath(10, 1.0);
    car.maxCurvature = std::numeric_limits<double>::infinity();
    EXPECT_EQ(TimingPlanner(car).plan(path, {}, {}).status, TimingStatus::InvalidInput);
    car = testVehicle();
    car.maxCurvature = 1e7;
    const TimingResult big = TimingPlanner(car).plan(path, {}, {});
    EXPECT_EQ(big.status, TimingStatus::InvalidInput);
    EXPECT_NE(big.message.find("covering circles"), std::string::npos) << big.message;
    TimingOptions o;
    o.curvatureBound = std::numeric_limits<double>::infinity();
    EXPECT_EQ(TimingPlanner(testVehicle(), o).plan(path, {}, {}).status, TimingStatus::InvalidInput);
}

// A prediction written by the caller is checked like the built-in ones: a NaN radius, uncertainty or
// pose, or no motion at all used to be ignored (the car drove through the obstacle) or misreported,
// and a shape that throws escaped plan().
TEST(TimingInputChecks, CallersPredictionsAreValidated)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    const GeometricPath path = straightPath(11, 1.0);
    using Fault = BrokenPrediction::Fault;
    for (const Fault f :
         {Fault::NaNRadius, Fault::NaNUncertainty, Fault::NoSegments, Fault::NaNPose, Fault::ThrowingShape})
    {
        const ObstacleList obstacles{std::make_shared<BrokenPrediction>(5.0, f)};
        const TimingResult r = planner.plan(path, {}, obstacles);
        EXPECT_EQ(r.status, TimingStatus::InvalidInput) << "fault " << static_cast<int>(f) << ": " << r.message;
        EXPECT_TRUE(r.trajectory.empty());
    }
    // The same prediction without a fault blocks the path (a disk standing on it forever).
    const ObstacleList standing{std::make_shared<BrokenPrediction>(5.0, Fault::None)};
    EXPECT_EQ(planner.plan(path, {}, standing).status, TimingStatus::NoSafeTiming);
}

// A caller geometry returning NaN gave an "optimal" result with NaN rows.
TEST(TimingInputChecks, NonFiniteCallerGeometryIsInvalidInput)
{
    const VehicleParams car = testVehicle();
    const GeometricPath path = straightPath(10, 1.0);
    const PathGeometry nanGeometry = [](double s)
    {
        PathNode n;
        n.pose = {s > 4.0 ? NaN : s, 0.0, 0.0};
        n.s = s;
        return n;
    };
    const TimingResult r = TimingPlanner(car).plan(path, {}, {}, nanGeometry);
    EXPECT_EQ(r.status, TimingStatus::InvalidInput) << r.message;
    EXPECT_TRUE(r.trajectory.empty());
}

// "The start pose is in collision" was reported when only the first segment is blocked; the start pose
// itself free. The message now says which. (Since the car at rest can wait at the start, the stationary
// case of this test is timed, departing after the disk has gone; the message is checked for a moving
// start, which cannot wait, and for a wait that the start pose's own safe interval cuts short.)
TEST(TimingInputChecks, StartBlockedMessageSaysWhetherTheStartPoseIsFree)
{
    const VehicleParams car = testVehicle();
    const TimingPlanner planner(car);
    const GeometricPath path = straightPath(21, 1.0);
    // A disk ahead of the front bumper until 3 s, then gone: the start pose is free throughout.
    const double front = 0.5 * car.length;
    const auto aheadDisk = std::make_shared<ScriptedObstaclePrediction>(makeObstacle(
        ObstacleShape::disk(0.5),
        {{0.0, {front + 1.3, 0.0, 0.0}}, {3.0, {front + 1.3, 0.0, 0.0}}, {3.01, {front + 1.3, 50.0, 0.0}}}));
    const ObstacleList ahead{aheadDisk};
    StartMotion moving;
    moving.speed = 0.5;
    const TimingResult r = planner.plan(path, moving, ahead);
    ASSERT_EQ(r.status, TimingStatus::NoSafeTiming) << r.message;
    EXPECT_EQ(r.blockingNode, 0);
    EXPECT_NE(r.message.find("start pose is free"), std::string::npos) << r.message;
    // At rest the car waits for the disk to go.
    const TimingResult waited = planner.plan(path, {}, ahead);
    ASSERT_TRUE(waited.ok()) << waited.message;
    EXPECT_GE(waited.departureTime, 3.0);
    // ... unless the start pose is hit (from 2 s) before the first segment opens (3 s).
    const ObstacleList hitFromBehind{
        aheadDisk,
        std::make_shared<ScriptedObstaclePrediction>(makeObstacle(
            ObstacleShape::disk(0.5), {{0.0, {-12.0, 0.0, 0.0}}, {2.0, {-1.5, 0.0, 0.0}}, {2.2, {-1.5, 30.0, 0.0}}}))};
    const TimingResult cut = planner.plan(path, {}, hitFromBehind);
    ASSERT_EQ(cut.status, TimingStatus::NoSafeTiming) << cut.message;
    EXPECT_EQ(cut.blockingNode, 0);
    EXPECT_NE(cut.message.find("start pose is free"), std::string::npos) << cut.message;
    EXPECT_NE(cut.message.find("waiting at the start does not help"), std::string::npos) << cut.message;
    // A disk on the start pose: the old message, and it is true.
    const ObstacleList onStart{
        std::make_shared<ScriptedObstaclePrediction>(makeObstacle(ObstacleShape::disk(1.0), {{0.0, {0.0, 0.0, 0.0}}}))};
    const TimingResult p = planner.plan(path, {}, onStart);
    ASSERT_EQ(p.status, TimingStatus::NoSafeTiming);
    EXPECT_EQ(p.blockingNode, 0);
    EXPECT_NE(p.message.find("start pose is in collision"), std::string::npos) << p.message;
}
