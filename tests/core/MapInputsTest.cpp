// Map data as other tools write it: closed and rounded polygon rings (GeoJSON, SVG) and ROS
// map_server map YAML + PGM pairs (map_saver), plus the reversing key.
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "MinimalScenario.h"
#include "TestTempDir.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/RosMapYaml.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"

using namespace lastmile;
using json = nlohmann::json;

namespace
{
    using test::minimalScenario;

    /** Exactly what ROS map_saver writes next to map.pgm. */
    const char *const MAP_SAVER_YAML = "image: map.pgm\n"
                                       "resolution: 0.050000\n"
                                       "origin: [-10.000000, -10.000000, 0.000000]\n"
                                       "negate: 0\n"
                                       "occupied_thresh: 0.65\n"
                                       "free_thresh: 0.196\n"
                                       "\n";

    /**
     * A 3 x 2 map as map_saver writes it (P5, its comment line, 0 occupied, 254 free, 205 unknown).
     * Top image row (map row 1): 0, 254, 205; bottom image row (map row 0): 205, 0, 254.
     */
    std::string mapSaverPgm()
    {
        std::string pgm = "P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n3 2\n255\n";
        for (int v : {0, 254, 205, 205, 0, 254})
            pgm += static_cast<char>(v);
        return pgm;
    }

    class MapFolder
    {
    public:
        MapFolder() { std::filesystem::create_directories(dir_.file("maps")); }
        void write(const std::string &name, const std::string &content) const { dir_.write(name, content); }
        Scenario parse(const json &j) const { return parseScenario(j.dump(), dir_.file("s.json"), dir_.path()); }
        Scenario parseGrid(const json &grid) const
        {
            json j = minimalScenario();
            j["static_obstacles"] = json::array({grid});
            return parse(j);
        }
        const test::TempDir &dir() const { return dir_; }

    private:
        test::TempDir dir_;
    };

    /** Expects parsing \e j to fail at \e keyPath with \e reasonPart in the reason. */
    void expectError(const MapFolder &folder, const json &j, const std::string &keyPath, const std::string &reasonPart)
    {
        try
        {
            folder.parse(j);
            ADD_FAILURE() << "accepted; expected an error at " << keyPath;
        }
        catch (const ScenarioError &e)
        {
            EXPECT_EQ(e.keyPath(), keyPath) << e.what();
            EXPECT_NE(e.reason().find(reasonPart), std::string::npos) << e.what();
        }
    }

    json withGrid(const json &grid)
    {
        json j = minimalScenario();
        j["static_obstacles"] = json::array({grid});
        return j;
    }

    json withPolygon(const json &vertices)
    {
        return withGrid({{"type", "polygon"}, {"vertices", vertices}});
    }
} // namespace

TEST(MapInputs, GeoJsonClosedRingWithRoundedClosingVertexReadsAsItsPolygon)
{
    // A GeoJSON ring: closed, and the closing vertex 10 um off the first after rounding.
    const json ring = json::parse("[[1, 1], [5, 1], [5, 3], [1, 3], [1.00001, 0.99999]]");
    std::vector<Eigen::Vector2d> raw;
    for (const auto &v : ring)
        raw.emplace_back(v[0].get<double>(), v[1].get<double>());
    ASSERT_FALSE(isSimplePolygon(raw)); // control: the ring as written is not a simple polygon
    MapFolder folder;
    const Scenario s = folder.parse(withPolygon(ring));
    const auto &poly = std::get<PolygonObstacle>(s.staticObstacles[0]);
    ASSERT_EQ(poly.vertices.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_EQ(poly.vertices[i], raw[i]) << i; // the first four exactly as written
}

TEST(MapInputs, ExactlyClosedRingAndRoundedRepeatsAreMerged)
{
    MapFolder folder;
    // Exactly closed (SVG "Z" written out), and a vertex repeated 0.5 mm off.
    const Scenario s =
        folder.parse(withPolygon(json::parse("[[0, 0], [4, 0], [4.0005, 0.0003], [4, 2], [0, 2], [0, 0]]")));
    const auto &v = std::get<PolygonObstacle>(s.staticObstacles[0]).vertices;
    ASSERT_EQ(v.size(), 4u);
    EXPECT_EQ(v[1], Eigen::Vector2d(4, 0));
    EXPECT_EQ(v[2], Eigen::Vector2d(4, 2));
    // 2 mm apart is two vertices: the short edge stays (a thin notch is real geometry).
    const Scenario t = folder.parse(withPolygon(json::parse("[[0, 0], [4, 0], [4.002, 0], [4, 2], [0, 2]]")));
    EXPECT_EQ(std::get<PolygonObstacle>(t.staticObstacles[0]).vertices.size(), 5u);
}

TEST(MapInputs, ARingThatMergesBelowThreeVerticesSaysSo)
{
    MapFolder folder;
    expectError(folder, withPolygon(json::parse("[[0, 0], [3, 0], [3.0002, 0], [0, 0.0001]]")),
                "static_obstacles[0].vertices", "2 after dropping the closing vertex");
    // A real self-crossing is still rejected after the clean-up.
    expectError(folder, withPolygon(json::parse("[[0, 0], [2, 2], [2, 0], [0, 2], [0, 0]]")),
                "static_obstacles[0].vertices", "not simple");
}

TEST(MapInputs, MapSaverYamlParsesToItsValues)
{
    const RosMapYaml m = parseRosMapYaml(MAP_SAVER_YAML);
    EXPECT_EQ(m.image, "map.pgm");
    EXPECT_EQ(m.resolution, 0.05);
    EXPECT_EQ(m.origin, Eigen::Vector2d(-10, -10));
    EXPECT_EQ(m.yaw, 0.0);
    EXPECT_FALSE(m.negate);
    EXPECT_EQ(m.occupiedThresh, 0.65);
    EXPECT_EQ(m.freeThresh, 0.196);
    EXPECT_EQ(m.mode, RosMapMode::Trinary);
    // nav2's map_saver adds mode; block-style lists and quoted strings are the same YAML.
    const RosMapYaml n =
        parseRosMapYaml("image: \"m.pgm\"\nmode: raw\nresolution: 0.1\norigin:\n  - 1\n  - 2\n  - 0.5\n"
                        "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.25\n");
    EXPECT_EQ(n.image, "m.pgm");
    EXPECT_EQ(n.mode, RosMapMode::Raw);
    EXPECT_EQ(n.origin, Eigen::Vector2d(1, 2));
    EXPECT_EQ(n.yaw, 0.5);
    EXPECT_TRUE(n.negate);
}

TEST(MapInputs, MapYamlErrorsNameTheKey)
{
    const auto keyOf = [](const std::string &text)
    {
        try
        {
            parseRosMapYaml(text);
        }
        catch (const RosMapYamlError &e)
        {
            return e.key();
        }
        return std::string("accepted");
    };
    const std::string ok = MAP_SAVER_YAML;
    EXPECT_EQ(keyOf(ok), "accepted");
    EXPECT_EQ(keyOf(ok + "ocupied_thresh: 0.6\n"), "ocupied_thresh");
    EXPECT_EQ(keyOf(ok + "resolution: 0.1\n"), "resolution"); // repeated
    EXPECT_EQ(keyOf("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"),
              "free_thresh");
    EXPECT_EQ(keyOf("image: map.pgm\nresolution: -1\n"), "resolution");
    EXPECT_EQ(keyOf("image: map.pgm\norigin: [0, 0]\n"), "origin");
    EXPECT_EQ(keyOf("origin: [0, .nan, 0]\n"), "origin[1]");
    EXPECT_EQ(keyOf("negate: 2\n"), "negate");
    EXPECT_EQ(keyOf("mode: binary\n"), "mode");
    EXPECT_EQ(keyOf("occupied_thresh: 0.5\nfree_thresh: 0.6\nimage: a\nresolution: 1\norigin: [0,0,0]\nnegate: 0\n"),
              "free_thresh");
    EXPECT_EQ(keyOf("[1, 2]"), "");
    EXPECT_EQ(keyOf("image: [unclosed\n"), "");
    EXPECT_EQ(keyOf(std::string(100000, '[')), ""); // refused before yaml-cpp recurses into it
}

TEST(MapInputs, MapSaverPairReadsWithRosThresholds)
{
    MapFolder folder;
    folder.write("maps/campus.yaml", MAP_SAVER_YAML);
    folder.write("maps/map.pgm", mapSaverPgm());
    const Scenario s = folder.parseGrid({{"type", "occupancy_grid"}, {"yaml", "maps/campus.yaml"}});
    const auto &g = std::get<OccupancyGridObstacle>(s.staticObstacles[0]);
    EXPECT_EQ(g.imagePath, folder.dir().file("maps/map.pgm")); // relative to the YAML, not the scenario
    EXPECT_EQ(g.resolution, 0.05);
    EXPECT_EQ(g.origin, Eigen::Vector2d(-10, -10));
    ASSERT_EQ(g.cols, 3);
    ASSERT_EQ(g.rows, 2);
    // Occupancy (255 - v)/255: 0 -> 1 (occupied), 254 -> 0.004 (free), 205 -> 0.196078 (unknown: not < 0.196).
    EXPECT_TRUE(g.isOccupied(0, 1));
    EXPECT_FALSE(g.isOccupied(1, 1));
    EXPECT_FALSE(g.isOccupied(2, 1)); // unknown counts as free by default
    EXPECT_FALSE(g.isOccupied(0, 0));
    EXPECT_TRUE(g.isOccupied(1, 0));
    EXPECT_FALSE(g.isOccupied(2, 0));

    const Scenario u =
        folder.parseGrid({{"type", "occupancy_grid"}, {"yaml", "maps/campus.yaml"}, {"unknown", "occupied"}});
    const auto &h = std::get<OccupancyGridObstacle>(u.staticObstacles[0]);
    EXPECT_TRUE(h.isOccupied(2, 1)); // the unknown cells
    EXPECT_TRUE(h.isOccupied(0, 0));
    EXPECT_FALSE(h.isOccupied(1, 1)); // free stays free
    EXPECT_FALSE(h.isOccupied(2, 0));
}

TEST(MapInputs, ModesAndNegateMeanWhatTheyMeanToMapServer)
{
    MapFolder folder;
    // Values 0, 50, 100, 120 in one row.
    std::string pgm = "P5 4 1 255\n";
    for (int v : {0, 50, 100, 120})
        pgm += static_cast<char>(v);
    folder.write("maps/m.pgm", pgm);
    const auto occupiedCells = [&](const std::string &extra, const std::string &unknown)
    {
        folder.write("maps/m.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                    "free_thresh: 0.3\n" +
                                        extra);
        const Scenario s =
            folder.parseGrid({{"type", "occupancy_grid"}, {"yaml", "maps/m.yaml"}, {"unknown", unknown}});
        const auto &g = std::get<OccupancyGridObstacle>(s.staticObstacles[0]);
        std::string cells;
        for (int c = 0; c < 4; ++c)
            cells += g.isOccupied(c, 0) ? '#' : '.';
        return cells;
    };
    // trinary / scale: occupancy (255 - v)/255 = 1, 0.80, 0.61, 0.53: two above 0.65, two between.
    EXPECT_EQ(occupiedCells("negate: 0\nmode: trinary\n", "free"), "##..");
    EXPECT_EQ(occupiedCells("negate: 0\nmode: trinary\n", "occupied"), "####");
    EXPECT_EQ(occupiedCells("negate: 0\nmode: scale\n", "occupied"), "####");
    // negate: occupancy v/255 = 0, 0.20, 0.39, 0.47: free, free, between, between.
    EXPECT_EQ(occupiedCells("negate: 1\n", "free"), "....");
    EXPECT_EQ(occupiedCells("negate: 1\n", "occupied"), "..##");
    // raw: the value in percent: 0, 0.5 (between), 1.0 (occupied), 120 (not an occupancy: unknown).
    EXPECT_EQ(occupiedCells("negate: 0\nmode: raw\n", "free"), "..#.");
    EXPECT_EQ(occupiedCells("negate: 0\nmode: raw\n", "occupied"), ".###");
}

TEST(MapInputs, RotatedOriginPutsEachPixelWhereRosPutsIt)
{
    MapFolder folder;
    folder.write("maps/map.pgm", mapSaverPgm());
    folder.write("maps/r.yaml", "image: map.pgm\nresolution: 0.5\norigin: [2.0, 1.0, 1.5707963267948966]\n"
                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const Scenario s = folder.parseGrid({{"type", "occupancy_grid"}, {"yaml", "maps/r.yaml"}});
    const auto &g = std::get<OccupancyGridObstacle>(s.staticObstacles[0]);
    EXPECT_EQ(g.yaw, 1.5707963267948966);
    // Turned a quarter left about (2, 1): the grid's +x (columns) runs along world +y and its +y (rows)
    // along world -x, so the centre of cell (col, row) is (2 - (row + 0.5) 0.5, 1 + (col + 0.5) 0.5).
    for (int col = 0; col < 3; ++col)
        for (int row = 0; row < 2; ++row)
        {
            const Eigen::Vector2d expected(2.0 - (row + 0.5) * 0.5, 1.0 + (col + 0.5) * 0.5);
            EXPECT_LT((g.gridToWorld(col + 0.5, row + 0.5) - expected).norm(), 1e-12) << col << "," << row;
        }
}

TEST(MapInputs, YamlFormErrorsNameTheScenarioKeyAndTheYamlKey)
{
    MapFolder folder;
    folder.write("maps/map.pgm", mapSaverPgm());
    folder.write("maps/ok.yaml", MAP_SAVER_YAML);
    folder.write("maps/bad.yaml", std::string(MAP_SAVER_YAML) + "mode: fuzzy\n");
    folder.write("maps/noimage.yaml", "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const json yamlGrid = {{"type", "occupancy_grid"}, {"yaml", "maps/ok.yaml"}};
    for (const char *excluded : {"image", "resolution", "origin", "occupied_thresh", "negate"})
    {
        json g = yamlGrid;
        g[excluded] = 0;
        expectError(folder, withGrid(g), std::string("static_obstacles[0].") + excluded, "together with \"yaml\"");
    }
    json g = yamlGrid;
    g["free_thresh"] = 0.2;
    expectError(folder, withGrid(g), "static_obstacles[0].free_thresh", "unknown key");
    g = yamlGrid;
    g["unknown"] = "maybe";
    expectError(folder, withGrid(g), "static_obstacles[0].unknown", "\"free\" or \"occupied\"");
    expectError(folder, withGrid({{"type", "occupancy_grid"}, {"yaml", "maps/bad.yaml"}}), "static_obstacles[0].yaml",
                "mode: must be trinary");
    expectError(folder, withGrid({{"type", "occupancy_grid"}, {"yaml", "maps/none.yaml"}}), "static_obstacles[0].yaml",
                "none.yaml");
    expectError(folder, withGrid({{"type", "occupancy_grid"}, {"yaml", "maps/noimage.yaml"}}),
                "static_obstacles[0].yaml", "gone.pgm");
    // The image form has no free_thresh, so it has no "unknown" either.
    expectError(folder,
                withGrid({{"type", "occupancy_grid"},
                          {"image", "maps/map.pgm"},
                          {"resolution", 0.05},
                          {"origin", {0, 0}},
                          {"unknown", "free"}}),
                "static_obstacles[0].unknown", "only allowed with \"yaml\"");
}

TEST(MapInputs, MaxReverseSpeedIsParsedWithinItsRange)
{
    MapFolder folder;
    json j = minimalScenario();
    EXPECT_EQ(folder.parse(j).vehicle.maxReverseSpeed, 0.0); // default
    j["vehicle"]["max_reverse_speed"] = 0;
    EXPECT_EQ(folder.parse(j).vehicle.maxReverseSpeed, 0.0);
    j["vehicle"]["max_reverse_speed"] = -1;
    expectError(folder, j, "vehicle.max_reverse_speed", "must not be negative");
    j["vehicle"]["max_reverse_speed"] = 1.5;
    EXPECT_EQ(folder.parse(j).vehicle.maxReverseSpeed, 1.5);
    j["vehicle"]["max_reverse_speed"] = 1e-5; // a crawl: every reversing plan would run out of time
    expectError(folder, j, "vehicle.max_reverse_speed", "must be in [0.1, 50] m/s");
}

TEST(MapInputs, TrajectoryCsvReadsSignedSpeed)
{
    test::TempDir dir;
    const std::string file =
        dir.write("t.csv", "t,x,y,theta,kappa,s,v,a\n0,0,0,0,0,0,0,-1\n0.1,-0.005,0,0,0,0.005,-0.1,-1\n");
    const Trajectory t = readTrajectoryCsv(file);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[1].v, -0.1);
    EXPECT_EQ(t[1].x, -0.005);
}

TEST(MapInputs, ExactGeometryJudgesATurnedGridByItsTurnedCells)
{
    // Oracle: each occupied cell as its world-frame square (corners from gridToWorld, checked above
    // against the hand-derived quarter turn), brute force over all cells.
    OccupancyGridObstacle g;
    g.origin = Eigen::Vector2d(3.0, -2.0);
    g.yaw = 0.7;
    g.resolution = 0.5;
    g.cols = 6;
    g.rows = 4;
    g.occupied = {1, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    Scenario s;
    s.staticObstacles.push_back(g);
    Scenario unturned = s;
    std::get<OccupancyGridObstacle>(unturned.staticObstacles[0]).yaw = 0.0;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> x(-1.0, 8.0), y(-4.0, 5.0), heading(-3.2, 3.2), side(0.05, 1.5);
    int differsWhenUnturned = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const RectangleCorners r = orientedRectangle({x(rng), y(rng), heading(rng)}, side(rng), side(rng));
        double oracle = std::numeric_limits<double>::infinity();
        for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
                if (g.isOccupied(col, row))
                {
                    const std::vector<Eigen::Vector2d> cell{g.gridToWorld(col, row), g.gridToWorld(col + 1, row),
                                                            g.gridToWorld(col + 1, row + 1),
                                                            g.gridToWorld(col, row + 1)};
                    oracle = std::min(oracle, polygonPolygonDistance(r, cell));
                }
        ASSERT_NEAR(rectangleStaticClearance(r, s), oracle, 1e-9) << i;
        if (oracle > 1e-9 || oracle == 0.0)
        {
            ASSERT_EQ(rectangleHitsStaticObstacle(r, s), oracle == 0.0) << i;
        }
        if (std::abs(rectangleStaticClearance(r, unturned) - oracle) > 1e-6)
            ++differsWhenUnturned;
    }
    EXPECT_GT(differsWhenUnturned, 500); // control: ignoring the yaw gets many wrong
}
