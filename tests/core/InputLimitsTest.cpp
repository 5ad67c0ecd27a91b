// Input limits: each reader reads a bounded number of bytes, and values outside the documented
// plausible ranges are rejected at their key path instead of running for minutes or failing
// deep inside the planner.
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "MinimalScenario.h"
#include "TestTempDir.h"
#include "lastmile/core/InputLimits.h"
#include "lastmile/core/PgmImage.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"

using namespace lastmile;
using json = nlohmann::json;

namespace
{
    using test::minimalScenario;

    /** The key path and reason of the error parsing \e edit(minimalScenario()) in \e dir; "accepted" if none. */
    std::string errorOf(const test::TempDir &dir, const std::function<void(json &)> &edit)
    {
        json j = minimalScenario();
        edit(j);
        try
        {
            parseScenario(j.dump(), dir.file("s.json"), dir.path());
        }
        catch (const ScenarioError &e)
        {
            return e.keyPath() + ": " + e.reason();
        }
        return "accepted";
    }

    bool startsWith(const std::string &s, const std::string &prefix)
    {
        return s.rfind(prefix, 0) == 0;
    }
} // namespace

TEST(InputLimits, ReadsAtMostTheLimit)
{
    test::TempDir dir;
    const std::string file = dir.write("f", std::string(1000, 'x'));
    EXPECT_EQ(readInputFile(file, 1000, "test file").size(), 1000u); // exactly the limit
    try
    {
        readInputFile(file, 999, "test file");
        ADD_FAILURE() << "read a file above the limit";
    }
    catch (const InputFileError &e)
    {
        EXPECT_EQ(e.kind(), InputFileError::Kind::TooLarge);
        EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
        EXPECT_NE(e.reason().find("the limit for a test file"), std::string::npos);
    }
    EXPECT_THROW(readInputFile(dir.file("missing"), 10, "test file"), InputFileError);
}

TEST(InputLimits, DevZeroFailsAsEveryKindOfInput)
{
    try
    {
        loadScenario("/dev/zero");
        ADD_FAILURE() << "accepted /dev/zero";
    }
    catch (const ScenarioError &e)
    {
        EXPECT_EQ(e.file(), "/dev/zero");
        EXPECT_NE(e.reason().find("larger than"), std::string::npos) << e.what();
    }
    EXPECT_THROW(readPgm("/dev/zero"), InputFileError);
    EXPECT_THROW(readTrajectoryCsv("/dev/zero"), InputFileError);
    test::TempDir dir;
    EXPECT_TRUE(startsWith(
        errorOf(dir,
                [](json &j)
                {
                    j["static_obstacles"] = {
                        {{"type", "occupancy_grid"}, {"image", "/dev/zero"}, {"resolution", 0.1}, {"origin", {0, 0}}}};
                }),
        "static_obstacles[0].image: cannot read '/dev/zero': larger than"));
    EXPECT_TRUE(startsWith(errorOf(dir,
                                   [](json &j) {
                                       j["static_obstacles"] = {{{"type", "occupancy_grid"}, {"yaml", "/dev/zero"}}};
                                   }),
                           "static_obstacles[0].yaml: cannot read '/dev/zero': larger than"));
}

TEST(InputLimits, VehicleValuesOutsideTheirRangesNameTheKey)
{
    test::TempDir dir;
    EXPECT_EQ(errorOf(dir, [](json &) {}), "accepted"); // control
    const auto vehicle = [&](const char *key, double value)
    { return errorOf(dir, [&](json &j) { j["vehicle"][key] = value; }); };
    EXPECT_TRUE(startsWith(vehicle("length", 1e-300), "vehicle.length: must be in [0.1, 30] m"));
    EXPECT_TRUE(startsWith(vehicle("width", 11), "vehicle.width: must be in [0.1, 10] m"));
    EXPECT_TRUE(startsWith(vehicle("max_curvature", 1e-300), "vehicle.max_curvature: must be in [0.001, 100]"));
    EXPECT_TRUE(startsWith(vehicle("max_curvature", 3), "vehicle.max_curvature: max_curvature * length"));
    EXPECT_TRUE(startsWith(vehicle("max_curvature_rate", 1e9), "vehicle.max_curvature_rate: must be in"));
    EXPECT_TRUE(startsWith(vehicle("max_speed", 1e-5), "vehicle.max_speed: must be in [0.1, 50] m/s"));
    EXPECT_TRUE(startsWith(vehicle("max_accel", 1e-9), "vehicle.max_accel: must be in [0.01, 20] m/s^2"));
    // The limits themselves are accepted.
    EXPECT_EQ(vehicle("max_speed", MAX_SPEED_RANGE.min), "accepted");
    EXPECT_EQ(vehicle("max_accel", MAX_ACCEL_RANGE.max), "accepted");
}

TEST(InputLimits, CoordinatesAndBoundsStayInTheirRanges)
{
    test::TempDir dir;
    EXPECT_EQ(
        errorOf(
            dir,
            [](json &j) {
                j["static_obstacles"] = {{{"type", "polygon"}, {"vertices", {{1e308, 0}, {1e308, 1e308}, {0, 1e308}}}}};
            }),
        "static_obstacles[0].vertices[0][0]: must be in [-1e+06, 1e+06] m (got 1e+308)");
    EXPECT_TRUE(startsWith(errorOf(dir, [](json &j) { j["bounds"]["xmin"] = -1e308; }), "bounds.xmin: must be in"));
    EXPECT_TRUE(startsWith(errorOf(dir, [](json &j) { j["bounds"]["ymax"] = 2000; }),
                           "bounds.ymax: the height ymax - ymin must be in [0, 2000] m (got 2020)"));
    EXPECT_TRUE(startsWith(errorOf(dir,
                                   [](json &j)
                                   {
                                       j["moving_obstacles"] = {{{"id", "a"},
                                                                 {"shape", {{"type", "disk"}, {"radius", 1}}},
                                                                 {"trajectory", {{{"t", 1e300}, {"x", 0}, {"y", 0}}}}}};
                                   }),
                           "moving_obstacles[0].trajectory[0].t: must be in"));
    EXPECT_TRUE(startsWith(errorOf(dir, [](json &j) { j["time_limit"] = 1e6; }), "time_limit: must be in"));
    EXPECT_TRUE(startsWith(errorOf(dir,
                                   [](json &j) {
                                       j["sensing"] = {{"position_noise_std", 1e308}};
                                   }),
                           "sensing.position_noise_std: must be in [0, 100] m"));
}

TEST(InputLimits, CountsOfVerticesPointsObstaclesAndCellsAreBounded)
{
    test::TempDir dir;
    json big = json::array();
    for (std::size_t i = 0; i <= MAX_POLYGON_VERTICES; ++i)
        big.push_back({std::cos(i * 1e-3), std::sin(i * 1e-3)});
    EXPECT_EQ(errorOf(dir,
                      [&](json &j) {
                          j["static_obstacles"] = {{{"type", "polygon"}, {"vertices", big}}};
                      }),
              "static_obstacles[0].vertices: more than 5000 vertices in one polygon (got 5001)");

    json cloud = json::array();
    for (std::size_t i = 0; i < MAX_TOTAL_POINTS / 2 + 1; ++i)
        cloud.push_back({0.0, 0.0});
    const json points = {{"type", "points"}, {"radius", 0.1}, {"points", cloud}};
    EXPECT_EQ(errorOf(dir, [&](json &j) { j["static_obstacles"] = {points}; }), "accepted"); // control: half
    EXPECT_EQ(errorOf(dir,
                      [&](json &j) {
                          j["static_obstacles"] = {points, points};
                      }),
              "static_obstacles[1]: more than 200000 points in all static obstacles together");

    json many = json::array();
    for (std::size_t i = 0; i <= MAX_MOVING_OBSTACLES; ++i)
        many.push_back({{"id", "m" + std::to_string(i)},
                        {"shape", {{"type", "disk"}, {"radius", 0.3}}},
                        {"trajectory", {{{"t", 0}, {"x", 30}, {"y", 30}}}}});
    EXPECT_EQ(errorOf(dir, [&](json &j) { j["moving_obstacles"] = many; }),
              "moving_obstacles: more than 1000 moving obstacles (got 1001)");

    // A grid of 1000 x 1000 occupied cells is accepted; two of them exceed the total.
    PgmImage black;
    black.width = black.height = 1000;
    black.pixels.assign(1000000, 0);
    dir.write("black.pgm", formatPgm(black));
    const json grid = {{"type", "occupancy_grid"}, {"image", "black.pgm"}, {"resolution", 0.01}, {"origin", {5, 5}}};
    EXPECT_EQ(errorOf(dir, [&](json &j) { j["static_obstacles"] = {grid}; }), "accepted");
    EXPECT_EQ(errorOf(dir,
                      [&](json &j) {
                          j["static_obstacles"] = {grid, grid};
                      }),
              "static_obstacles[1]: more than 1000000 occupied grid cells in all static obstacles together");
    // Too many pixels is found from the header alone.
    dir.write("huge.pgm", "P5 4097 4096 255\n");
    EXPECT_NE(errorOf(dir,
                      [&](json &j)
                      {
                          json g = grid;
                          g["image"] = "huge.pgm";
                          j["static_obstacles"] = {g};
                      })
                  .find("more than 16777216 pixels"),
              std::string::npos);
}
