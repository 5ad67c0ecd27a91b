// A robot's program that knows lastmile only through the installed package: it drives the
// replanning loop for a few cycles on a small road it builds in code, with its own detections of a
// pedestrian crossing far ahead, and checks what a robot relies on: a first path, a trajectory every
// cycle that starts where the robot is, and outcomes and reasons it can act on.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <lastmile/replanning/ReplanningLoop.h>

namespace
{
    int fail(const std::string &what)
    {
        std::fprintf(stderr, "replanning_app: %s\n", what.c_str());
        return 1;
    }

    /** The static map: a 40 m road, a parked box beside it, start at rest, goal at its end. */
    lastmile::Scenario road()
    {
        lastmile::Scenario map;
        map.bounds = {-5.0, -6.0, 40.0, 6.0};
        map.vehicle.maxCurvatureRate = 0.15;
        map.start.pose = {0.0, 0.0, 0.0};
        map.goal.pose = {30.0, 0.0, 0.0};
        lastmile::PolygonObstacle parked;
        parked.vertices = {{12.0, 3.0}, {16.0, 3.0}, {16.0, 5.0}, {12.0, 5.0}};
        map.staticObstacles.push_back(parked);
        return map;
    }

    /** What the robot's perception reports at \e t: a pedestrian walking across the road at x = 35. */
    lastmile::timing::DetectionScan pedestrianAt(double t)
    {
        lastmile::timing::Detection d;
        d.position = Eigen::Vector2d(35.0, -5.0 + 1.0 * t);
        d.shape.type = lastmile::ObstacleShape::Type::Disk;
        d.shape.radius = 0.4;
        lastmile::timing::DetectionScan scan;
        scan.t = t;
        scan.detections.push_back(d);
        return scan;
    }
} // namespace

int main()
{
    lastmile::replanning::ReplanningConfig config;
    config.tracker.measurementStd = 0.05; // the robot's sensor noise
    lastmile::replanning::ReplanningLoop loop(road(), config, 7);
    if (!loop.initialize())
        return fail("no first path: " + loop.initialFailure());

    lastmile::replanning::EgoState ego; // at rest at the start
    int moving = 0;
    for (int k = 0; k <= 30; ++k)
    {
        ego.t = k * config.cycle;
        const lastmile::replanning::CycleReport report = loop.cycle(ego, {pedestrianAt(ego.t)});
        if (report.reason.empty())
            return fail("cycle " + std::to_string(k) + " gave no reason");
        const lastmile::replanning::PlannedMotion &trajectory = loop.trajectory();
        if (trajectory.empty())
            return fail("cycle " + std::to_string(k) + " gave no trajectory");
        const lastmile::replanning::CarState now = trajectory.stateAt(ego.t);
        if (std::hypot(now.pose.x - ego.pose.x, now.pose.y - ego.pose.y) > 1e-6)
            return fail("the trajectory does not start where the robot is");
        // The robot executes the trajectory exactly until the next cycle.
        const lastmile::replanning::CarState next = trajectory.stateAt(ego.t + config.cycle);
        ego.pose = next.pose;
        ego.kappa = next.kappa;
        ego.v = next.v;
        ego.a = next.a;
        if (next.v > 0.0)
            ++moving;
        std::printf("t %.1f %s: %s\n", report.t, toString(report.outcome), report.reason.c_str());
    }
    if (loop.tracker().confirmedTracks().size() != 1)
        return fail("the pedestrian is not a confirmed track");
    if (moving == 0 || !(ego.pose.x > 1.0))
        return fail("the robot never drove off");
    if (!(loop.trajectory().endTime() > ego.t))
        return fail("the trajectory ends before the goal is reached");
    std::printf("replanning_app: ok, at x = %.2f m after %.1f s\n", ego.pose.x, ego.t);
    return 0;
}
