// A user's program that knows lastmile only through the installed package: it plans a short
// problem with CurveBiRRT through OMPL's SimpleSetup and times the path with the timing library,
// checking closed-form facts, so the test fails when headers, libraries or transitive
// dependencies are not usable from outside.
#include <cmath>
#include <cstdio>

#include <ompl/util/Console.h>

#include <lastmile/core/Footprint.h>
#include <lastmile/ompl_ext/planner/CurveBiRRT.h>
#include <lastmile/ompl_ext/planner/ScenarioSetup.h>
#include <lastmile/ompl_ext/spaces/CurveSegment.h>
#include <lastmile/timing/TimingPlanner.h>

int main()
{
    const lastmile::CircleFootprint car(4.0, 1.8);
    const double expected = std::sqrt((16.0 + 9.0 * 1.8 * 1.8) / 36.0);
    if (car.circleCount() != 3 || std::abs(car.radius() - expected) > 1e-12)
    {
        std::fprintf(stderr, "footprint radius %g, expected %g\n", car.radius(), expected);
        return 1;
    }

    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    lastmile::Scenario sc;
    sc.bounds = {-5.0, -8.0, 30.0, 8.0};
    sc.vehicle.maxCurvatureRate = 0.15;
    sc.goal.pose = {20.0, 2.0, 0.0};
    const auto ss = lastmile::makeScenarioSetup(sc);
    auto planner = std::dynamic_pointer_cast<lastmile::CurveBiRRT>(ss->getPlanner());
    planner->setSeed(7);
    if (ss->solve(5.0) != ompl::base::PlannerStatus::EXACT_SOLUTION || !ss->getSolutionPath().check())
    {
        std::fprintf(stderr, "CurveBiRRT found no valid path\n");
        return 1;
    }
    const auto &segments = planner->solutionSegments();
    const double length = lastmile::totalLength(segments);
    if (length < std::hypot(20.0, 2.0) - 1e-9) // a path is never shorter than the straight line
    {
        std::fprintf(stderr, "path length %g shorter than the straight line\n", length);
        return 1;
    }

    const lastmile::timing::TimingPlanner timing(sc.vehicle);
    const lastmile::timing::TimingResult timed = timing.plan(
        lastmile::segmentNodes(segments), {}, {}, [&segments](double s) { return lastmile::pathStateAt(segments, s); });
    if (!timed.ok() || !(timed.timestamps.back() >= timed.minimumTime - 1e-9))
    {
        std::fprintf(stderr, "timing failed: %s\n", timed.message.c_str());
        return 1;
    }
    std::printf("outside project: path %.2f m, timed %.2f s (minimum %.2f s): ok\n", length, timed.timestamps.back(),
                timed.minimumTime);
    return 0;
}
