#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "lastmile/core/GeneratedWorlds.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

#include "../../support/PathChecks.h"

using namespace lastmile;
namespace ob = ompl::base;

// A few seeds of every generated kind are solved by CurveBiRRT within an iteration budget (not a time
// limit), and the path passes the independent checks (exact rectangle every 2 cm, limits, ends). A
// generator that put the goal in an obstacle or walled it in would end with INVALID_GOAL or TIMEOUT.
TEST(GeneratedWorlds, AFewSeedsOfEachKindAreSolvable)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    constexpr unsigned long ITERATIONS = 200000;
    for (GeneratedWorldKind kind : {GeneratedWorldKind::ParkingAisles, GeneratedWorldKind::Warehouse,
                                    GeneratedWorldKind::CampusGrid, GeneratedWorldKind::PolygonBuildings})
        for (std::uint64_t seed = 1; seed <= 3; ++seed)
        {
            const Scenario sc = makeGeneratedWorld(kind, seed);
            const auto ss = makeScenarioSetup(sc);
            const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
            planner->setSeed(static_cast<unsigned>(seed));
            const ob::PlannerStatus status = ss->solve(
                ob::PlannerTerminationCondition([planner] { return planner->iterationCount() >= ITERATIONS; }));
            ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << sc.name;
            const std::vector<CurveSegment> &path = planner->solutionSegments();
            EXPECT_EQ(test::firstPathViolation(sc, path), "") << sc.name;
            // Control: a 5 cm disk on the path's middle vertex is found by the same checks.
            Scenario blocked = sc;
            DiskObstacle disk;
            disk.centre = {path[path.size() / 2].start.pose.x, path[path.size() / 2].start.pose.y};
            disk.radius = 0.05;
            blocked.staticObstacles.emplace_back(disk);
            EXPECT_NE(test::firstPathViolation(blocked, path).find("collision"), std::string::npos) << sc.name;
        }
}
