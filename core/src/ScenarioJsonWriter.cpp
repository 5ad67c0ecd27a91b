// formatScenarioJson(): the scenario model written back in the "lastmile.scenario/1" format.
#include <cmath>
#include <stdexcept>
#include <variant>

#include <nlohmann/json.hpp>

#include "lastmile/core/ScenarioIO.h"

namespace lastmile
{
    namespace
    {
        using Json = nlohmann::ordered_json;

        double finite(double value, const char *key)
        {
            if (!std::isfinite(value))
                throw std::invalid_argument(std::string("formatScenarioJson: ") + key + " is not finite");
            return value;
        }

        Json point(const Eigen::Vector2d &p)
        {
            return Json::array({finite(p.x(), "a vertex"), finite(p.y(), "a vertex")});
        }

        Json pointList(const std::vector<Eigen::Vector2d> &points)
        {
            Json list = Json::array();
            for (const Eigen::Vector2d &p : points)
                list.push_back(point(p));
            return list;
        }

        Json vehicleJson(const VehicleParams &v)
        {
            Json j{{"length", finite(v.length, "vehicle.length")},
                   {"width", finite(v.width, "vehicle.width")},
                   {"max_curvature", finite(v.maxCurvature, "vehicle.max_curvature")}};
            if (std::isfinite(v.maxCurvatureRate))
                j["max_curvature_rate"] = v.maxCurvatureRate;
            j["max_speed"] = finite(v.maxSpeed, "vehicle.max_speed");
            j["max_accel"] = finite(v.maxAccel, "vehicle.max_accel");
            if (v.maxReverseSpeed > 0.0)
                j["max_reverse_speed"] = finite(v.maxReverseSpeed, "vehicle.max_reverse_speed");
            return j;
        }

        Json staticObstacleJson(const StaticObstacle &obstacle)
        {
            if (const auto *d = std::get_if<DiskObstacle>(&obstacle))
                return {{"type", "disk"},
                        {"x", finite(d->centre.x(), "disk x")},
                        {"y", finite(d->centre.y(), "disk y")},
                        {"radius", finite(d->radius, "disk radius")}};
            if (const auto *p = std::get_if<PolygonObstacle>(&obstacle))
                return {{"type", "polygon"}, {"vertices", pointList(p->vertices)}};
            if (const auto *q = std::get_if<PointsObstacle>(&obstacle))
                return {{"type", "points"},
                        {"radius", finite(q->radius, "points radius")},
                        {"points", pointList(q->points)}};
            throw std::invalid_argument("formatScenarioJson: an occupancy grid is not written (its image is a file)");
        }

        Json movingObstacleJson(const MovingObstacle &o)
        {
            Json shape = o.shape.type == ObstacleShape::Type::Disk
                             ? Json{{"type", "disk"}, {"radius", finite(o.shape.radius, "shape radius")}}
                             : Json{{"type", "box"},
                                    {"length", finite(o.shape.length, "shape length")},
                                    {"width", finite(o.shape.width, "shape width")}};
            Json trajectory = Json::array();
            for (const Waypoint &w : o.trajectory.waypoints())
                trajectory.push_back({{"t", finite(w.t, "waypoint t")},
                                      {"x", finite(w.pose.x, "waypoint x")},
                                      {"y", finite(w.pose.y, "waypoint y")},
                                      {"theta", finite(w.pose.theta, "waypoint theta")}});
            return {{"id", o.id}, {"shape", shape}, {"trajectory", trajectory}};
        }
    } // namespace

    std::string formatScenarioJson(const Scenario &sc)
    {
        Json j;
        j["format"] = "lastmile.scenario/1";
        j["name"] = sc.name;
        if (!sc.description.empty())
            j["description"] = sc.description;
        j["bounds"] = {{"xmin", finite(sc.bounds.xmin, "bounds")},
                       {"ymin", finite(sc.bounds.ymin, "bounds")},
                       {"xmax", finite(sc.bounds.xmax, "bounds")},
                       {"ymax", finite(sc.bounds.ymax, "bounds")}};
        j["vehicle"] = vehicleJson(sc.vehicle);
        j["start"] = {{"x", finite(sc.start.pose.x, "start")},
                      {"y", finite(sc.start.pose.y, "start")},
                      {"theta", finite(sc.start.pose.theta, "start")},
                      {"kappa", finite(sc.start.kappa, "start.kappa")},
                      {"v", finite(sc.start.v, "start.v")}};
        j["goal"] = {{"x", finite(sc.goal.pose.x, "goal")},
                     {"y", finite(sc.goal.pose.y, "goal")},
                     {"theta", finite(sc.goal.pose.theta, "goal")},
                     {"position_tolerance", finite(sc.goal.positionTolerance, "goal.position_tolerance")},
                     {"heading_tolerance", finite(sc.goal.headingTolerance, "goal.heading_tolerance")}};
        j["static_obstacles"] = Json::array();
        for (const StaticObstacle &o : sc.staticObstacles)
            j["static_obstacles"].push_back(staticObstacleJson(o));
        j["moving_obstacles"] = Json::array();
        for (const MovingObstacle &o : sc.movingObstacles)
            j["moving_obstacles"].push_back(movingObstacleJson(o));
        j["sensing"] = {{"rate_hz", finite(sc.sensing.rateHz, "sensing.rate_hz")},
                        {"position_noise_std", finite(sc.sensing.positionNoiseStd, "sensing.position_noise_std")},
                        {"seed", sc.sensing.seed}};
        j["time_limit"] = finite(sc.timeLimit, "time_limit");
        return j.dump(2) + "\n";
    }
} // namespace lastmile
