#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "TestTempDir.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/PgmImage.h"
#include "lastmile/core/ScenarioIO.h"

using namespace lastmile;
using json = nlohmann::json;

namespace
{
    /** The format document's example scenario. */
    json specExample()
    {
        return json::parse(R"({
  "format": "lastmile.scenario/1",
  "name": "cross",
  "description": "free text, optional",
  "bounds": {"xmin": -10, "ymin": -10, "xmax": 40, "ymax": 40},
  "vehicle": {"length": 4.0, "width": 1.8, "max_curvature": 0.25, "max_curvature_rate": 0.15,
              "max_speed": 3.0, "max_accel": 1.0},
  "start": {"x": 0, "y": 0, "theta": 0, "kappa": 0, "v": 0},
  "goal":  {"x": 20, "y": 20, "theta": 0.785, "position_tolerance": 0.5, "heading_tolerance": 0.1},
  "static_obstacles": [
    {"type": "disk", "x": 5, "y": 5, "radius": 1.0},
    {"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 1], [0, 1]]},
    {"type": "points", "radius": 0.05, "points": [[7.1, 3.2], [7.2, 3.3]]},
    {"type": "occupancy_grid", "image": "map.pgm", "resolution": 0.05,
     "origin": [-10, -10], "occupied_thresh": 0.65, "negate": 0}
  ],
  "moving_obstacles": [
    {"id": "truck", "shape": {"type": "box", "length": 6.0, "width": 2.2},
     "trajectory": [{"t": 0, "x": 30, "y": 10, "theta": 3.14159}, {"t": 8, "x": -5, "y": 10}]},
    {"id": "walker", "shape": {"type": "disk", "radius": 0.35},
     "trajectory": [{"t": 0, "x": 12, "y": -3}, {"t": 10, "x": 12, "y": 15}]}
  ],
  "sensing": {"rate_hz": 10, "position_noise_std": 0.1, "seed": 42},
  "time_limit": 60
})");
    }

    /**
     * A 3 x 2 map. Top image row (values 0, 100, 255) is map row 1; bottom image row (200, 89, 90)
     * is map row 0. Occupancy (255 - v)/255 > 0.65 holds for v < 89.25: 0 and 89 are occupied.
     */
    PgmImage testMap()
    {
        PgmImage img;
        img.width = 3;
        img.height = 2;
        img.maxval = 255;
        img.pixels = {0, 100, 255, 200, 89, 90};
        return img;
    }

    /** Parses \e j in a temp folder holding map.pgm; returns the scenario. */
    class ScenarioFiles
    {
    public:
        ScenarioFiles() { dir_.write("map.pgm", formatPgm(testMap())); }
        const test::TempDir &dir() const { return dir_; }
        std::string file() const { return dir_.file("scenario.json"); }
        Scenario parse(const json &j) const { return parseScenario(j.dump(), file(), dir_.path()); }

    private:
        test::TempDir dir_;
    };

    /** Expects a ScenarioError at \e keyPath whose message names the file. */
    void expectError(const ScenarioFiles &files, const std::function<void(json &)> &edit, const std::string &keyPath,
                     const std::string &reasonPart = "")
    {
        json j = specExample();
        edit(j);
        try
        {
            files.parse(j);
            ADD_FAILURE() << "accepted; expected an error at '" << keyPath << "'";
        }
        catch (const ScenarioError &e)
        {
            EXPECT_EQ(e.keyPath(), keyPath) << e.what();
            EXPECT_EQ(e.file(), files.file());
            const std::string what = e.what();
            EXPECT_NE(what.find(files.file()), std::string::npos) << what;
            EXPECT_NE(what.find(keyPath), std::string::npos) << what;
            EXPECT_NE(e.reason().find(reasonPart), std::string::npos) << what;
        }
    }

    ScriptedTrajectory headingsOf(const ScenarioFiles &files, const json &trajectory)
    {
        json j = specExample();
        j["moving_obstacles"][0]["trajectory"] = trajectory;
        return files.parse(j).movingObstacles[0].trajectory;
    }
} // namespace

TEST(ScenarioIO, SpecExampleParsesCompletely)
{
    ScenarioFiles files;
    const Scenario s = files.parse(specExample());
    EXPECT_EQ(s.name, "cross");
    EXPECT_EQ(s.description, "free text, optional");
    EXPECT_EQ(s.bounds.xmin, -10.0);
    EXPECT_EQ(s.bounds.ymax, 40.0);
    EXPECT_EQ(s.vehicle.length, 4.0);
    EXPECT_EQ(s.vehicle.width, 1.8);
    EXPECT_EQ(s.vehicle.maxCurvature, 0.25);
    EXPECT_EQ(s.vehicle.maxCurvatureRate, 0.15);
    EXPECT_EQ(s.vehicle.maxSpeed, 3.0);
    EXPECT_EQ(s.vehicle.maxAccel, 1.0);
    EXPECT_EQ(s.start.pose.x, 0.0);
    EXPECT_EQ(s.start.kappa, 0.0);
    EXPECT_EQ(s.goal.pose.theta, 0.785);
    EXPECT_EQ(s.goal.positionTolerance, 0.5);
    EXPECT_EQ(s.goal.headingTolerance, 0.1);

    ASSERT_EQ(s.staticObstacles.size(), 4u);
    const auto &disk = std::get<DiskObstacle>(s.staticObstacles[0]);
    EXPECT_EQ(disk.centre, Eigen::Vector2d(5, 5));
    EXPECT_EQ(disk.radius, 1.0);
    const auto &poly = std::get<PolygonObstacle>(s.staticObstacles[1]);
    ASSERT_EQ(poly.vertices.size(), 4u);
    EXPECT_EQ(poly.vertices[2], Eigen::Vector2d(2, 1));
    const auto &pts = std::get<PointsObstacle>(s.staticObstacles[2]);
    EXPECT_EQ(pts.radius, 0.05);
    ASSERT_EQ(pts.points.size(), 2u);
    EXPECT_EQ(pts.points[1], Eigen::Vector2d(7.2, 3.3));
    const auto &grid = std::get<OccupancyGridObstacle>(s.staticObstacles[3]);
    EXPECT_EQ(grid.cols, 3);
    EXPECT_EQ(grid.rows, 2);
    EXPECT_EQ(grid.resolution, 0.05);
    EXPECT_EQ(grid.origin, Eigen::Vector2d(-10, -10));
    EXPECT_EQ(grid.imagePath, files.dir().file("map.pgm"));
    // Row 0 is the bottom image row (200, 89, 90); row 1 the top one (0, 100, 255).
    EXPECT_FALSE(grid.isOccupied(0, 0));
    EXPECT_TRUE(grid.isOccupied(1, 0));
    EXPECT_FALSE(grid.isOccupied(2, 0));
    EXPECT_TRUE(grid.isOccupied(0, 1));
    EXPECT_FALSE(grid.isOccupied(1, 1));
    EXPECT_FALSE(grid.isOccupied(2, 1));
    EXPECT_FALSE(grid.isOccupied(3, 0)); // outside the map

    ASSERT_EQ(s.movingObstacles.size(), 2u);
    const MovingObstacle &truck = s.movingObstacles[0];
    EXPECT_EQ(truck.id, "truck");
    EXPECT_EQ(truck.shape.type, ObstacleShape::Type::Box);
    EXPECT_EQ(truck.shape.length, 6.0);
    EXPECT_EQ(truck.shape.width, 2.2);
    ASSERT_EQ(truck.trajectory.waypoints().size(), 2u);
    EXPECT_DOUBLE_EQ(truck.trajectory.waypoints()[0].pose.theta, 3.14159);
    // No theta and no later waypoint: from the earlier waypoint (30,10) to (-5,10), i.e. pi.
    EXPECT_DOUBLE_EQ(truck.trajectory.waypoints()[1].pose.theta, M_PI);
    const MovingObstacle &walker = s.movingObstacles[1];
    EXPECT_EQ(walker.shape.type, ObstacleShape::Type::Disk);
    EXPECT_EQ(walker.shape.radius, 0.35);
    EXPECT_DOUBLE_EQ(walker.trajectory.waypoints()[0].pose.theta, M_PI / 2);
    EXPECT_DOUBLE_EQ(walker.trajectory.waypoints()[1].pose.theta, M_PI / 2);
    EXPECT_NEAR(walker.trajectory.poseAt(5.0).y, 6.0, 1e-12);

    EXPECT_EQ(s.sensing.rateHz, 10.0);
    EXPECT_EQ(s.sensing.positionNoiseStd, 0.1);
    EXPECT_EQ(s.sensing.seed, 42u);
    EXPECT_EQ(s.timeLimit, 60.0);
}

TEST(ScenarioIO, OptionalKeysTakeTheirDocumentedDefaults)
{
    ScenarioFiles files;
    json j = specExample();
    for (const char *k : {"name", "description", "static_obstacles", "moving_obstacles", "sensing", "time_limit"})
        j.erase(k);
    j["vehicle"].erase("max_curvature_rate");
    j["start"].erase("kappa");
    j["start"].erase("v");
    j["goal"].erase("position_tolerance");
    j["goal"].erase("heading_tolerance");
    const Scenario s = files.parse(j);
    EXPECT_EQ(s.name, "scenario"); // the file name without folder and extension
    EXPECT_EQ(s.description, "");
    EXPECT_TRUE(std::isinf(s.vehicle.maxCurvatureRate));
    EXPECT_EQ(s.start.kappa, 0.0);
    EXPECT_EQ(s.start.v, 0.0);
    EXPECT_EQ(s.goal.positionTolerance, 0.5);
    EXPECT_EQ(s.goal.headingTolerance, 0.1);
    EXPECT_TRUE(s.staticObstacles.empty());
    EXPECT_TRUE(s.movingObstacles.empty());
    EXPECT_EQ(s.sensing.rateHz, 10.0);
    EXPECT_EQ(s.sensing.positionNoiseStd, 0.1);
    EXPECT_EQ(s.sensing.seed, 42u);
    EXPECT_EQ(s.timeLimit, 60.0);

    json partial = specExample();
    partial["sensing"] = json::object({{"seed", 7}});
    const Scenario p = files.parse(partial);
    EXPECT_EQ(p.sensing.seed, 7u);
    EXPECT_EQ(p.sensing.rateHz, 10.0);
}

TEST(ScenarioIO, LoadScenarioResolvesTheImageAgainstTheFileFolder)
{
    test::TempDir dir;
    std::filesystem::create_directories(dir.file("maps"));
    dir.write("maps/map.pgm", formatPgm(testMap(), false));
    json j = specExample();
    j["static_obstacles"][3]["image"] = "maps/map.pgm";
    const std::string path = dir.write("world.json", j.dump(2));
    const Scenario s = loadScenario(path);
    EXPECT_TRUE(std::get<OccupancyGridObstacle>(s.staticObstacles[3]).isOccupied(1, 0));
    try
    {
        loadScenario(dir.file("absent.json"));
        ADD_FAILURE() << "missing file accepted";
    }
    catch (const ScenarioError &e)
    {
        EXPECT_EQ(e.file(), dir.file("absent.json"));
        EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos);
    }
}

TEST(ScenarioIO, OccupancyThresholdNegateAndSixteenBit)
{
    ScenarioFiles files;
    PgmImage img;
    img.width = 4;
    img.height = 1;
    img.maxval = 1000;
    img.pixels = {0, 349, 350, 1000};
    files.dir().write("deep.pgm", formatPgm(img));
    json j = specExample();
    j["static_obstacles"][3]["image"] = "deep.pgm";
    // (1000 - v)/1000 > 0.65  <=>  v < 350.
    auto g = std::get<OccupancyGridObstacle>(files.parse(j).staticObstacles[3]);
    EXPECT_TRUE(g.isOccupied(0, 0));
    EXPECT_TRUE(g.isOccupied(1, 0));
    EXPECT_FALSE(g.isOccupied(2, 0)); // exactly 0.65 is not "exceeds"
    EXPECT_FALSE(g.isOccupied(3, 0));
    j["static_obstacles"][3]["negate"] = 1;
    // v/1000 > 0.65  <=>  v > 650.
    g = std::get<OccupancyGridObstacle>(files.parse(j).staticObstacles[3]);
    EXPECT_FALSE(g.isOccupied(0, 0));
    EXPECT_FALSE(g.isOccupied(2, 0));
    EXPECT_TRUE(g.isOccupied(3, 0));
    j["static_obstacles"][3]["negate"] = true;
    EXPECT_TRUE(std::get<OccupancyGridObstacle>(files.parse(j).staticObstacles[3]).negate);
}

TEST(ScenarioIO, WaypointHeadingRules)
{
    ScenarioFiles files;
    // Toward the next waypoint at a different position, skipping repeats; explicit theta wins.
    ScriptedTrajectory tr = headingsOf(files, json::parse(R"([{"t":0,"x":0,"y":0}, {"t":1,"x":0,"y":0},
        {"t":2,"x":0,"y":3}, {"t":3,"x":0,"y":3,"theta":2.0}, {"t":4,"x":-4,"y":3}])"));
    EXPECT_DOUBLE_EQ(tr.waypoints()[0].pose.theta, M_PI / 2);
    EXPECT_DOUBLE_EQ(tr.waypoints()[1].pose.theta, M_PI / 2);
    EXPECT_DOUBLE_EQ(tr.waypoints()[2].pose.theta, M_PI); // next different position is (-4, 3)
    EXPECT_DOUBLE_EQ(tr.waypoints()[3].pose.theta, 2.0);
    EXPECT_DOUBLE_EQ(tr.waypoints()[4].pose.theta, M_PI); // from (0,3), the last earlier different one
    // From the LAST earlier waypoint at a different position: (1,0) -> (1,1) is pi/2, not (0,0)'s pi/4.
    tr = headingsOf(files, json::parse(R"([{"t":0,"x":0,"y":0}, {"t":1,"x":1,"y":0}, {"t":2,"x":1,"y":1},
        {"t":3,"x":1,"y":1}])"));
    EXPECT_DOUBLE_EQ(tr.waypoints()[2].pose.theta, M_PI / 2);
    EXPECT_DOUBLE_EQ(tr.waypoints()[3].pose.theta, M_PI / 2);
    // All at one place: 0. A single waypoint: 0.
    tr = headingsOf(files, json::parse(R"([{"t":0,"x":5,"y":5}, {"t":1,"x":5,"y":5}])"));
    EXPECT_EQ(tr.waypoints()[0].pose.theta, 0.0);
    EXPECT_EQ(tr.waypoints()[1].pose.theta, 0.0);
    tr = headingsOf(files, json::parse(R"([{"t":0,"x":5,"y":5}])"));
    EXPECT_EQ(tr.waypoints()[0].pose.theta, 0.0);
    // Explicit headings are wrapped into (-pi, pi].
    tr = headingsOf(files, json::parse(R"([{"t":0,"x":5,"y":5,"theta":7.0}])"));
    EXPECT_NEAR(tr.waypoints()[0].pose.theta, 7.0 - 2 * M_PI, 1e-12);
}

TEST(ScenarioIO, RejectsInvalidJson)
{
    ScenarioFiles files;
    for (const char *text : {"{", "", "[1, 2", "{\"format\": }", "{\"bounds\": {\"xmin\": 1e999}}"})
    {
        try
        {
            parseScenario(text, files.file(), files.dir().path());
            ADD_FAILURE() << "accepted: " << text;
        }
        catch (const ScenarioError &e)
        {
            EXPECT_EQ(e.keyPath(), "");
            EXPECT_NE(std::string(e.what()).find(files.file()), std::string::npos);
            EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos);
        }
    }
}

// A folder given as the scenario was reported as "not valid JSON ... unexpected end of input".
TEST(ScenarioIO, ADirectoryIsReportedAsSuch)
{
    const test::TempDir dir;
    try
    {
        loadScenario(dir.path());
        ADD_FAILURE() << "accepted a directory";
    }
    catch (const ScenarioError &e)
    {
        EXPECT_NE(std::string(e.what()).find(dir.path()), std::string::npos);
        EXPECT_NE(e.reason().find("is a directory"), std::string::npos) << e.what();
    }
    EXPECT_THROW(readFile(dir.path()), std::runtime_error);
}

TEST(ScenarioIO, RejectsWrongFormat)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["format"] = "lastmile.scenario/2"; }, "format", "lastmile.scenario/1");
    expectError(
        files, [](json &j) { j.erase("format"); }, "format", "missing");
    expectError(
        files, [](json &j) { j["format"] = 1; }, "format", "string");
    expectError(
        files, [](json &j) { j = json::array(); }, "", "object");
    // Another version's keys are not reported as typos: the version is the problem.
    expectError(
        files,
        [](json &j)
        {
            j["format"] = "lastmile.scenario/2";
            j["lanes"] = json::array();
        },
        "format", "lastmile.scenario/1");
}

TEST(ScenarioIO, RejectsUnknownKeysWithTheirPath)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["colour"] = "red"; }, "colour", "unknown key");
    expectError(
        files,
        [](json &j)
        {
            j["static_obstacles"][0].erase("radius");
            j["static_obstacles"][0]["radus"] = 1.0;
        },
        "static_obstacles[0].radus", "unknown key");
    expectError(
        files, [](json &j) { j["vehicle"]["height"] = 1.5; }, "vehicle.height");
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["trajectory"][1]["speed"] = 1; },
        "moving_obstacles[1].trajectory[1].speed");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0]["shape"]["radius"] = 1; }, "moving_obstacles[0].shape.radius");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["free_thresh"] = 0.2; }, "static_obstacles[3].free_thresh");
    expectError(
        files, [](json &j) { j["sensing"]["rate"] = 5; }, "sensing.rate");
}

TEST(ScenarioIO, RejectsDuplicateKeys)
{
    ScenarioFiles files;
    std::string text = specExample().dump();
    const std::string from = "\"radius\":1.0";
    text.replace(text.find(from), from.size(), "\"radius\":1.0,\"radius\":2.0");
    try
    {
        parseScenario(text, files.file(), files.dir().path());
        ADD_FAILURE() << "duplicate key accepted";
    }
    catch (const ScenarioError &e)
    {
        EXPECT_EQ(e.keyPath(), "static_obstacles[0].radius") << e.what();
        EXPECT_NE(e.reason().find("duplicate"), std::string::npos);
    }
    // Deep inside arrays of arrays and objects: the path counts every element before it.
    json j = specExample();
    j["moving_obstacles"][1]["trajectory"].push_back(json::parse(R"({"t": 12, "x": 1, "y": 2})"));
    text = j.dump();
    const std::string last = "\"t\":12";
    text.replace(text.find(last), last.size(), "\"t\":12,\"t\":13");
    try
    {
        parseScenario(text, files.file(), files.dir().path());
        ADD_FAILURE() << "duplicate key accepted";
    }
    catch (const ScenarioError &e)
    {
        EXPECT_EQ(e.keyPath(), "moving_obstacles[1].trajectory[2].t") << e.what();
    }
}

TEST(ScenarioIO, RejectsMissingRequiredKeys)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j.erase("bounds"); }, "bounds", "missing");
    expectError(
        files, [](json &j) { j.erase("vehicle"); }, "vehicle", "missing");
    expectError(
        files, [](json &j) { j["vehicle"].erase("length"); }, "vehicle.length", "missing");
    expectError(
        files, [](json &j) { j["start"].erase("theta"); }, "start.theta", "missing");
    expectError(
        files, [](json &j) { j["goal"].erase("y"); }, "goal.y", "missing");
    expectError(
        files, [](json &j) { j["bounds"].erase("ymax"); }, "bounds.ymax", "missing");
    expectError(
        files, [](json &j) { j["static_obstacles"][3].erase("image"); }, "static_obstacles[3].image", "missing");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0].erase("shape"); }, "moving_obstacles[0].shape", "missing");
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["trajectory"][1].erase("t"); },
        "moving_obstacles[1].trajectory[1].t", "missing");
    expectError(
        files, [](json &j) { j["static_obstacles"][1].erase("type"); }, "static_obstacles[1].type", "missing");
}

TEST(ScenarioIO, RejectsWrongTypes)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["bounds"]["xmin"] = "zero"; }, "bounds.xmin", "number");
    expectError(
        files, [](json &j) { j["name"] = 3; }, "name", "string");
    expectError(
        files, [](json &j) { j["vehicle"] = json::array(); }, "vehicle", "object");
    expectError(
        files, [](json &j) { j["static_obstacles"] = json::object(); }, "static_obstacles", "array");
    expectError(
        files,
        [](json &j) {
            j["static_obstacles"][1]["vertices"][2] = json::array({1, 2, 3});
        },
        "static_obstacles[1].vertices[2]", "pair");
    expectError(
        files, [](json &j) { j["static_obstacles"][1]["vertices"][2][1] = "1"; }, "static_obstacles[1].vertices[2][1]",
        "number");
    expectError(
        files, [](json &j) { j["static_obstacles"][0]["type"] = "sphere"; }, "static_obstacles[0].type",
        "unknown obstacle type");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0]["shape"]["type"] = "car"; }, "moving_obstacles[0].shape.type",
        "unknown shape type");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["negate"] = 2; }, "static_obstacles[3].negate");
    expectError(
        files, [](json &j) { j["sensing"]["seed"] = -1; }, "sensing.seed", "non-negative integer");
    expectError(
        files, [](json &j) { j["sensing"]["seed"] = 4.5; }, "sensing.seed", "non-negative integer");
    expectError(
        files, [](json &j) { j["start"]["v"] = true; }, "start.v", "number");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0]["trajectory"] = json::array(); },
        "moving_obstacles[0].trajectory", "at least one waypoint");
}

TEST(ScenarioIO, RejectsBadSizesAndValues)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["static_obstacles"][0]["radius"] = -1.0; }, "static_obstacles[0].radius", "positive");
    expectError(
        files, [](json &j) { j["static_obstacles"][0]["radius"] = 0.0; }, "static_obstacles[0].radius", "positive");
    expectError(
        files, [](json &j) { j["vehicle"]["width"] = -1.8; }, "vehicle.width", "positive");
    expectError(
        files, [](json &j) { j["vehicle"]["max_curvature_rate"] = 0; }, "vehicle.max_curvature_rate", "positive");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0]["shape"]["width"] = -2.2; }, "moving_obstacles[0].shape.width",
        "positive");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["resolution"] = 0; }, "static_obstacles[3].resolution",
        "positive");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["occupied_thresh"] = 1.5; },
        "static_obstacles[3].occupied_thresh");
    expectError(
        files, [](json &j) { j["goal"]["position_tolerance"] = 0; }, "goal.position_tolerance");
    expectError(
        files, [](json &j) { j["sensing"]["position_noise_std"] = -0.1; }, "sensing.position_noise_std");
    expectError(
        files, [](json &j) { j["time_limit"] = -5; }, "time_limit", "positive");
    expectError(
        files, [](json &j) { j["start"]["kappa"] = 0.3; }, "start.kappa", "max_curvature");
    expectError(
        files, [](json &j) { j["start"]["v"] = -1; }, "start.v");
    expectError(
        files, [](json &j) { j["start"]["v"] = 3.5; }, "start.v", "max_speed");
}

TEST(ScenarioIO, RejectsBadBounds)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["bounds"]["xmax"] = -10; }, "bounds.xmax", "greater");
    expectError(
        files, [](json &j) { j["bounds"]["xmin"] = 50; }, "bounds.xmax", "greater");
    expectError(
        files, [](json &j) { j["bounds"]["ymax"] = -20; }, "bounds.ymax", "greater");
}

TEST(ScenarioIO, RejectsBadPolygons)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["static_obstacles"][1]["vertices"] = json::parse("[[0,0],[1,0]]"); },
        "static_obstacles[1].vertices", "at least 3");
    // A bow tie crosses itself.
    expectError(
        files, [](json &j) { j["static_obstacles"][1]["vertices"] = json::parse("[[0,0],[2,2],[2,0],[0,2]]"); },
        "static_obstacles[1].vertices", "not simple");
    // Collinear: no area.
    expectError(
        files, [](json &j) { j["static_obstacles"][1]["vertices"] = json::parse("[[0,0],[1,1],[2,2]]"); },
        "static_obstacles[1].vertices", "not simple");
    // A vertex repeated further on (the ring touches itself there). A consecutive repeat is merged
    // instead (MapInputsTest).
    expectError(
        files,
        [](json &j) { j["static_obstacles"][1]["vertices"] = json::parse("[[0,0],[2,0],[1,1],[2,2],[0,2],[1,1]]"); },
        "static_obstacles[1].vertices", "not simple");
    // Non-convex but simple is fine, in either orientation.
    json j = specExample();
    j["static_obstacles"][1]["vertices"] = json::parse("[[0,0],[4,0],[4,4],[2,1],[0,4]]");
    EXPECT_NO_THROW(files.parse(j));
    j["static_obstacles"][1]["vertices"] = json::parse("[[0,4],[2,1],[4,4],[4,0],[0,0]]");
    EXPECT_NO_THROW(files.parse(j));
}

TEST(ScenarioIO, RejectsNonIncreasingWaypointTimes)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["trajectory"][1]["t"] = 0; },
        "moving_obstacles[1].trajectory[1].t", "strictly increasing");
    expectError(
        files,
        [](json &j) { j["moving_obstacles"][1]["trajectory"].push_back(json::parse(R"({"t": 10, "x": 0, "y": 0})")); },
        "moving_obstacles[1].trajectory[2].t", "strictly increasing");
    expectError(
        files, [](json &j) { j["moving_obstacles"][0]["trajectory"][1]["t"] = -1; },
        "moving_obstacles[0].trajectory[1].t", "strictly increasing");
}

TEST(ScenarioIO, RejectsStartOrGoalFootprintOutsideBounds)
{
    ScenarioFiles files;
    // The exact 4 x 1.8 rectangle: heading 0 at x = -8 touches xmin = -10 and is inside.
    json j = specExample();
    j["start"]["x"] = -8.0;
    EXPECT_NO_THROW(files.parse(j));
    expectError(
        files, [](json &j) { j["start"]["x"] = -8.001; }, "start", "bounds");
    // Heading pi/2 at x = -9.1: the side is at -10.
    j["start"]["theta"] = M_PI / 2;
    j["start"]["x"] = -9.1 + 1e-9;
    EXPECT_NO_THROW(files.parse(j));
    expectError(
        files,
        [](json &j)
        {
            j["start"]["theta"] = M_PI / 2;
            j["start"]["x"] = -9.2;
        },
        "start", "bounds");
    // Diagonal: corners reach further than the half length.
    expectError(
        files,
        [](json &j)
        {
            j["goal"]["x"] = 38.0;
            j["goal"]["theta"] = 0.785;
        },
        "goal", "bounds");
    expectError(
        files, [](json &j) { j["goal"]["y"] = 100; }, "goal", "bounds");
}

TEST(ScenarioIO, RejectsMissingOrCorruptImages)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["image"] = "absent.pgm"; }, "static_obstacles[3].image",
        "absent.pgm");
    files.dir().write("bad.pgm", "P5\n10 10\n255\nshort");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["image"] = "bad.pgm"; }, "static_obstacles[3].image",
        "truncated");
    files.dir().write("text.pgm", "hello");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["image"] = "text.pgm"; }, "static_obstacles[3].image", "PGM");
    expectError(
        files, [](json &j) { j["static_obstacles"][3]["image"] = ""; }, "static_obstacles[3].image");
}

TEST(ScenarioIO, RejectsBadMovingObstacleIds)
{
    ScenarioFiles files;
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["id"] = "truck"; }, "moving_obstacles[1].id", "duplicate");
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["id"] = "a,b"; }, "moving_obstacles[1].id");
    expectError(
        files, [](json &j) { j["moving_obstacles"][1]["id"] = ""; }, "moving_obstacles[1].id");
}
