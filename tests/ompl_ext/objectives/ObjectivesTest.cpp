// The optimisation objectives, their factory and their way into CurveBiRRT through planScenario().
// Oracles: closed forms (straight lines, arcs and clothoids, a wall at a known distance), dense
// quadrature, and the planner's own first path of the same seed. Every search is bounded by a counted
// number of termination checks, so the results do not depend on the host's speed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/Console.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/objectives/ClearanceObjective.h"
#include "lastmile/ompl_ext/objectives/CurvatureRateObjective.h"
#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    /** A space for the default car over a 400 m square around the origin. */
    ob::SpaceInformationPtr openSpace()
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        auto space = std::make_shared<CurvatureStateSpace>(VehicleParams());
        space->setBounds(Bounds{-200.0, -200.0, 200.0, 200.0});
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setup();
        return si;
    }

    /** The state at \e node, owned by \e si (freed by the caller's holder). */
    struct StatePair
    {
        ob::SpaceInformationPtr si;
        ob::State *from, *to;
        StatePair(ob::SpaceInformationPtr space, const PathNode &a, const PathNode &b)
            : si(std::move(space)), from(si->allocState()), to(si->allocState())
        {
            CurvatureStateSpace::fromNode(a, from);
            CurvatureStateSpace::fromNode(b, to);
        }
        ~StatePair()
        {
            si->freeState(from);
            si->freeState(to);
        }
    };

    /** The end node of \e curve driven from the origin. */
    PathNode endOf(const CubicCurvatureCurve &curve)
    {
        PathNode n;
        n.pose = curve.endPose();
        n.kappa = curve.kappaAt(curve.length());
        return n;
    }

    /** Simpson's rule on (dkappa/ds)^2 with 20 000 panels: an oracle independent of the closed form. */
    double quadratureCurvatureRateCost(const CubicCurvatureCurve &c)
    {
        const int n = 20000;
        const double h = c.length() / n;
        double sum = 0.0;
        for (int i = 0; i <= n; ++i)
        {
            const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            sum += w * std::pow(c.curvatureRateAt(i * h), 2);
        }
        return sum * h / 3.0;
    }

    /** True from the (checks + 1)-th evaluation on: a budget counted in work, not time. */
    TerminationConditionFactory countedChecks(unsigned long checks)
    {
        return [checks]
        {
            auto done = std::make_shared<unsigned long>(0);
            return ob::PlannerTerminationCondition([done, checks] { return (*done)++ >= checks; });
        };
    }

    bool passesNear(const std::vector<CurveSegment> &segments, const Eigen::Vector2d &centre, double radius)
    {
        for (const PathNode &n : sampleSegments(segments, 0.1))
            if ((Eigen::Vector2d(n.pose.x, n.pose.y) - centre).norm() < radius)
                return true;
        return false;
    }
} // namespace

TEST(ObjectiveFactory, KnowsLengthAndSmoothAndNamesTheUnknown)
{
    const auto ss = makeScenarioSetup(makeDiskWorld(1));
    const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
    EXPECT_EQ(objectiveNames(), (std::vector<std::string>{"length", "smooth"}));
    EXPECT_NE(std::dynamic_pointer_cast<ob::PathLengthOptimizationObjective>(makeObjective("length", si)), nullptr);

    const auto smooth = std::dynamic_pointer_cast<ob::MultiOptimizationObjective>(makeObjective("smooth", si));
    ASSERT_NE(smooth, nullptr);
    ASSERT_EQ(smooth->getObjectiveCount(), 3u);
    const SmoothObjectiveWeights w;
    EXPECT_NE(std::dynamic_pointer_cast<ob::PathLengthOptimizationObjective>(smooth->getObjective(0)), nullptr);
    EXPECT_NE(std::dynamic_pointer_cast<CurvatureRateObjective>(smooth->getObjective(1)), nullptr);
    EXPECT_NE(std::dynamic_pointer_cast<ClearanceObjective>(smooth->getObjective(2)), nullptr);
    EXPECT_EQ(smooth->getObjectiveWeight(0), w.length);
    EXPECT_EQ(smooth->getObjectiveWeight(1), w.curvatureRate);
    EXPECT_EQ(smooth->getObjectiveWeight(2), w.clearance);

    try
    {
        makeObjective("fastest", si);
        FAIL() << "an unknown name was accepted";
    }
    catch (const std::invalid_argument &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("\"fastest\""), std::string::npos) << what;
        EXPECT_NE(what.find("length, smooth"), std::string::npos) << what;
    }
    // "smooth" needs a world: none given and the space's checker is not a FootprintValidityChecker.
    EXPECT_THROW(makeObjective("smooth", openSpace()), std::invalid_argument);
}

TEST(CurvatureRateObjective, ClosedFormsOfLinesArcsClothoidsAndCubics)
{
    EXPECT_EQ(CurvatureRateObjective::curveCost(CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 12.0)), 0.0);
    EXPECT_EQ(CurvatureRateObjective::curveCost(CubicCurvatureCurve(0.2, 0.0, 0.0, 0.0, 5.0)), 0.0);
    // kappa = 0.1 - 0.03 s: (dkappa/ds)^2 integrates to rate^2 L.
    EXPECT_NEAR(CurvatureRateObjective::curveCost(CubicCurvatureCurve(0.1, -0.03, 0.0, 0.0, 7.0)), 0.03 * 0.03 * 7.0,
                1e-15);
    const CubicCurvatureCurve cubic(0.05, 0.02, -0.004, 0.0002, 9.0);
    EXPECT_NEAR(CurvatureRateObjective::curveCost(cubic), quadratureCurvatureRateCost(cubic), 1e-12);
    // Control: the cubic is not a clothoid, so the linear-only formula would be wrong.
    EXPECT_GT(std::abs(CurvatureRateObjective::curveCost(cubic) - 0.02 * 0.02 * 9.0), 1e-4);
}

TEST(CurvatureRateObjective, MotionCostsOfTheSolvedCurveBetweenStates)
{
    const ob::SpaceInformationPtr si = openSpace();
    const CurvatureRateObjective rate(si);
    const ob::PathLengthOptimizationObjective length(si);

    const PathNode origin;
    const StatePair straight(si, origin, endOf(CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, 10.0)));
    EXPECT_NEAR(rate.motionCost(straight.from, straight.to).value(), 0.0, 1e-10);
    EXPECT_NEAR(length.motionCost(straight.from, straight.to).value(), 10.0, 1e-6);
    EXPECT_EQ(rate.stateCost(straight.from).value(), 0.0);

    PathNode onArc;
    onArc.kappa = 0.1;
    const StatePair arc(si, onArc, endOf(CubicCurvatureCurve(0.1, 0.0, 0.0, 0.0, 6.0)));
    EXPECT_NEAR(rate.motionCost(arc.from, arc.to).value(), 0.0, 1e-8);

    const double sharpness = 0.02, L = 8.0;
    const StatePair clothoid(si, origin, endOf(CubicCurvatureCurve(0.0, sharpness, 0.0, 0.0, L)));
    EXPECT_NEAR(rate.motionCost(clothoid.from, clothoid.to).value(), sharpness * sharpness * L, 1e-7);
    EXPECT_NEAR(length.motionCost(clothoid.from, clothoid.to).value(), L, 1e-6);

    // A target behind the car has no forward curve: an infinite cost (never an edge of a valid path).
    PathNode behind;
    behind.pose = Pose2{-5.0, 0.0, 0.0};
    const StatePair back(si, origin, behind);
    EXPECT_FALSE(rate.isFinite(rate.motionCost(back.from, back.to)));
}

TEST(ClearanceObjective, PenalisesAWallCloserThanTheMarginByTheClosedForm)
{
    // A long wall whose near side is at y = Y; the car drives along y = 0, heading 0: each footprint
    // circle (centres on the axis) is Y - r from it, over the whole motion.
    const VehicleParams vehicle;
    const CircleFootprint fp(vehicle.length, vehicle.width);
    const ob::SpaceInformationPtr si = openSpace();
    const double margin = 1.0, L = 10.0;
    for (const double Y : {fp.radius() + 0.4, fp.radius() + 0.8, fp.radius() + 1.5})
    {
        const std::vector<StaticObstacle> wall{
            PolygonObstacle{{{-100.0, Y}, {100.0, Y}, {100.0, Y + 1.0}, {-100.0, Y + 1.0}}}};
        auto world = std::make_shared<const CollisionWorld>(Bounds{-200.0, -200.0, 200.0, 200.0}, wall, fp);
        const ClearanceObjective clearance(si, world, margin);
        const StatePair straight(si, PathNode(), endOf(CubicCurvatureCurve(0.0, 0.0, 0.0, 0.0, L)));
        const double c = Y - fp.radius();
        const double expected = c < margin ? L * std::pow(1.0 - c / margin, 2) : 0.0;
        EXPECT_NEAR(clearance.motionCost(straight.from, straight.to).value(), expected, 1e-6) << "Y " << Y;
    }
    const auto empty =
        std::make_shared<const CollisionWorld>(Bounds{-200.0, -200.0, 200.0, 200.0}, std::vector<StaticObstacle>{}, fp);
    EXPECT_THROW(ClearanceObjective(si, empty, 0.0), std::invalid_argument);
    EXPECT_THROW(ClearanceObjective(si, nullptr), std::invalid_argument);
}

// The planner's first path, with and without the default improvement: the same seed and problem give
// the same first path, and the default pipeline's result differs from it (it was improved).
TEST(ScenarioPlanning, FirstSolutionIsThePlannersFirstPath)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    for (const unsigned world : {3u, 7u})
    {
        const Scenario sc = makeDiskWorld(world);
        ScenarioPlanningOptions first = ScenarioPlanningOptions::firstSolution();
        const ScenarioPlan a = planScenario(sc, countedChecks(6000), first);
        const ScenarioPlan b =
            planScenario(sc, countedChecks(6000), defaultQualityOptions(std::numeric_limits<double>::infinity()));
        ASSERT_TRUE(a.solved() && b.solved()) << world;
        ASSERT_EQ(a.segments.size(), b.planner->firstSolutionSegments().size()) << world;
        for (std::size_t i = 0; i < a.segments.size(); ++i)
        {
            EXPECT_EQ(a.segments[i].start.pose.x, b.planner->firstSolutionSegments()[i].start.pose.x);
            EXPECT_EQ(a.segments[i].curve.length(), b.planner->firstSolutionSegments()[i].curve.length());
        }
        EXPECT_EQ(a.segments.size(), a.planner->firstSolutionSegments().size());
        EXPECT_LT(b.length, a.length - 0.5) << world; // control: the default's path is another one
    }
}

// A user's own objective reaches CurveBiRRT: path length plus a prohibitive cost for every motion that
// ends within an area the length-improved route passes through. With it the improved route keeps out.
namespace
{
    class AvoidAreaObjective : public ob::PathLengthOptimizationObjective
    {
    public:
        AvoidAreaObjective(const ob::SpaceInformationPtr &si, Eigen::Vector2d centre, double radius)
            : ob::PathLengthOptimizationObjective(si), centre_(std::move(centre)), radius_(radius)
        {
        }
        ob::Cost motionCost(const ob::State *s1, const ob::State *s2) const override
        {
            const PathNode n = CurvatureStateSpace::toNode(s2);
            const bool inside = (Eigen::Vector2d(n.pose.x, n.pose.y) - centre_).norm() < radius_;
            return ob::Cost(ob::PathLengthOptimizationObjective::motionCost(s1, s2).value() + (inside ? 1e4 : 0.0));
        }

    private:
        Eigen::Vector2d centre_;
        double radius_;
    };
} // namespace

TEST(ScenarioPlanning, AUsersObjectiveChangesTheRoute)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const Scenario sc = makeDiskWorld(3);
    ScenarioPlanningOptions byLength = defaultQualityOptions(std::numeric_limits<double>::infinity());
    byLength.shortcut = false;
    const ScenarioPlan lengthPlan = planScenario(sc, countedChecks(6000), byLength);
    ASSERT_TRUE(lengthPlan.solved());
    // The area: around the vertex of the length-improved route farthest from the first path.
    const std::vector<CurveSegment> &firstPath = lengthPlan.planner->firstSolutionSegments();
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double farthest = -1.0;
    for (const CurveSegment &seg : lengthPlan.segments)
    {
        const Eigen::Vector2d p(seg.start.pose.x, seg.start.pose.y);
        double d = std::numeric_limits<double>::infinity();
        for (const PathNode &n : sampleSegments(firstPath, 0.1))
            d = std::min(d, (Eigen::Vector2d(n.pose.x, n.pose.y) - p).norm());
        if (d > farthest)
            farthest = d, centre = p;
    }
    ASSERT_GT(farthest, 1.0);
    const double radius = 0.5 * farthest; // the first path keeps out of the area
    ASSERT_TRUE(passesNear(lengthPlan.segments, centre, radius));

    ScenarioPlanningOptions avoiding = byLength;
    avoiding.objectiveFactory = [&centre, radius](const ob::SpaceInformationPtr &si)
    { return std::make_shared<AvoidAreaObjective>(si, centre, radius); };
    const ScenarioPlan avoidPlan = planScenario(sc, countedChecks(6000), avoiding);
    ASSERT_TRUE(avoidPlan.solved());
    for (const CurveSegment &seg : avoidPlan.segments)
        EXPECT_GE((Eigen::Vector2d(seg.start.pose.x, seg.start.pose.y) - centre).norm(), radius);
    EXPECT_LT(avoidPlan.planner->bestCost(), 1e4);  // the planner compared by the user's costs
    EXPECT_NE(avoidPlan.length, lengthPlan.length); // another route than the length objective's
}
