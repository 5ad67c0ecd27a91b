#include "lastmile/core/ScenarioIO.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/InputLimits.h"
#include "lastmile/core/PgmImage.h"
#include "lastmile/core/RosMapYaml.h"

namespace lastmile
{
    namespace
    {
        using json = nlohmann::json;

        /** Consecutive polygon vertices closer than this are one vertex (rounded map data), m. */
        constexpr double POLYGON_VERTEX_MERGE_DISTANCE = 1e-3;

        std::string composeMessage(const std::string &file, const std::string &keyPath, const std::string &reason)
        {
            return file + ": " + (keyPath.empty() ? "" : keyPath + ": ") + reason;
        }

        std::string keyOf(const std::string &path, const std::string &key)
        {
            return path.empty() ? key : path + "." + key;
        }

        std::string indexOf(const std::string &path, std::size_t i)
        {
            return path + "[" + std::to_string(i) + "]";
        }

        std::string joinKeys(std::initializer_list<const char *> keys)
        {
            std::string s;
            for (const char *k : keys)
                s += (s.empty() ? "" : ", ") + std::string(k);
            return s;
        }

        /**
         * Finds the first key that appears twice in one JSON object (nlohmann keeps the last one
         * silently, which would hide a mistake just as an unknown key would), with its key path.
         */
        class DuplicateKeyFinder : public nlohmann::json_sax<json>
        {
        public:
            // A SAX pass (linear): nlohmann's parser callback rescans a whole array at the end of each object
            // in it, which made 1e5 waypoints take 2 s and 1e6 about 3 minutes.
            bool null() override { return value(); }
            bool boolean(bool) override { return value(); }
            bool number_integer(number_integer_t) override { return value(); }
            bool number_unsigned(number_unsigned_t) override { return value(); }
            bool number_float(number_float_t, const string_t &) override { return value(); }
            bool string(string_t &) override { return value(); }
            bool binary(binary_t &) override { return value(); }
            bool start_object(std::size_t) override
            {
                elementStarts();
                frames_.push_back({false, -1, "", {}});
                return true;
            }
            bool key(string_t &k) override
            {
                Frame &f = frames_.back();
                f.key = k;
                if (!f.keys.insert(f.key).second && duplicate_.empty())
                    duplicate_ = currentPath();
                return true;
            }
            bool end_object() override { return end(); }
            bool start_array(std::size_t) override
            {
                elementStarts();
                frames_.push_back({true, -1, "", {}});
                return true;
            }
            bool end_array() override { return end(); }
            bool parse_error(std::size_t, const std::string &, const nlohmann::detail::exception &) override
            {
                return false; // not reached: the text has been parsed before
            }

            /** Key path of the first duplicate, empty when there is none. */
            const std::string &duplicate() const { return duplicate_; }

        private:
            struct Frame
            {
                bool isArray;
                long index;
                std::string key;
                std::set<std::string> keys;
            };

            bool value()
            {
                elementStarts();
                return true;
            }

            bool end()
            {
                frames_.pop_back();
                return true;
            }

            void elementStarts()
            {
                if (!frames_.empty() && frames_.back().isArray)
                    ++frames_.back().index;
            }

            std::string currentPath() const
            {
                std::string path;
                for (const Frame &f : frames_)
                    path = f.isArray ? indexOf(path, static_cast<std::size_t>(f.index)) : keyOf(path, f.key);
                return path;
            }

            std::vector<Frame> frames_;
            std::string duplicate_;
        };

        /**
         * The occupancy of a pixel as ROS map_server computes it: (maxval - value) / maxval, or
         * value / maxval with negate; in raw mode the value itself in percent (after negate), where
         * values above 100 are unknown (NaN).
         */
        double pixelOccupancy(unsigned value, unsigned maxval, bool negate, RosMapMode mode)
        {
            if (mode == RosMapMode::Raw)
            {
                const unsigned raw = negate ? maxval - value : value;
                return raw <= 100 ? raw / 100.0 : std::numeric_limits<double>::quiet_NaN();
            }
            const double v = value, m = maxval;
            return negate ? v / m : (m - v) / m;
        }

        /**
         * Fills g.cols, g.rows and g.occupied from \e img: occupied above g.occupiedThresh, free below
         * \e freeThresh, and between them (or unknown) what g.unknownOccupied says.
         */
        void thresholdGrid(const PgmImage &img, RosMapMode mode, double freeThresh, OccupancyGridObstacle &g)
        {
            g.cols = img.width;
            g.rows = img.height;
            g.occupied.assign(img.pixels.size(), 0);
            for (int row = 0; row < g.rows; ++row)
                for (int col = 0; col < g.cols; ++col)
                {
                    // Row 0 is the bottom row of the map, which is the last row of the image.
                    const double occupancy = pixelOccupancy(img.at(col, g.rows - 1 - row),
                                                            static_cast<unsigned>(img.maxval), g.negate, mode);
                    const bool occupied =
                        occupancy > g.occupiedThresh || (g.unknownOccupied && !(occupancy < freeThresh));
                    g.occupied[static_cast<std::size_t>(row) * static_cast<std::size_t>(g.cols) +
                               static_cast<std::size_t>(col)] = occupied ? 1 : 0;
                }
        }

        /** The validating reader: every accessor names the key path in the error it throws. */
        class ScenarioParser
        {
        public:
            ScenarioParser(std::string file, std::string baseDir) : file_(std::move(file)), baseDir_(std::move(baseDir))
            {
            }

            Scenario parse(const std::string &text)
            {
                json root;
                try
                {
                    root = json::parse(text);
                }
                catch (const json::exception &e)
                {
                    // Includes numbers too large for a double (1e999): nlohmann rejects them here.
                    fail("", std::string("not valid JSON: ") + e.what());
                }
                DuplicateKeyFinder finder;
                json::sax_parse(text, &finder);
                if (!finder.duplicate().empty())
                    fail(finder.duplicate(), "duplicate key");
                return parseRoot(root);
            }

        private:
            [[noreturn]] void fail(const std::string &path, const std::string &reason) const
            {
                throw ScenarioError(file_, path, reason);
            }

            void expectObject(const json &j, const std::string &path) const
            {
                if (!j.is_object())
                    fail(path, std::string("must be an object, not ") + j.type_name());
            }

            void expectArray(const json &j, const std::string &path) const
            {
                if (!j.is_array())
                    fail(path, std::string("must be an array, not ") + j.type_name());
            }

            /** Unknown keys are errors: a typo must not silently fall back to a default. */
            void checkKeys(const json &j, const std::string &path, std::initializer_list<const char *> allowed) const
            {
                for (auto it = j.begin(); it != j.end(); ++it)
                    if (std::none_of(allowed.begin(), allowed.end(), [&](const char *k) { return it.key() == k; }))
                        fail(keyOf(path, it.key()), "unknown key (allowed here: " + joinKeys(allowed) + ")");
            }

            const json &required(const json &j, const std::string &path, const char *key) const
            {
                const auto it = j.find(key);
                if (it == j.end())
                    fail(keyOf(path, key), "missing required key");
                return *it;
            }

            double number(const json &j, const std::string &path) const
            {
                if (!j.is_number())
                    fail(path, std::string("must be a number, not ") + j.type_name());
                const double v = j.get<double>();
                if (!std::isfinite(v))
                    fail(path, "must be a finite number");
                return v;
            }

            double number(const json &obj, const std::string &path, const char *key) const
            {
                return number(required(obj, path, key), keyOf(path, key));
            }

            double optionalNumber(const json &obj, const std::string &path, const char *key, double fallback) const
            {
                return obj.contains(key) ? number(obj.at(key), keyOf(path, key)) : fallback;
            }

            double positive(double v, const std::string &path) const
            {
                if (!(v > 0.0))
                    fail(path, "must be positive (got " + formatRoundTrip(v) + ")");
                return v;
            }

            double nonNegative(double v, const std::string &path) const
            {
                if (!(v >= 0.0))
                    fail(path, "must not be negative (got " + formatRoundTrip(v) + ")");
                return v;
            }

            /** \e v when it lies in \e range (docs/formats.md, "Input limits"); an error at \e path otherwise. */
            double within(double v, const ValueRange &range, const std::string &path) const
            {
                if (!range.contains(v))
                    fail(path, range.violation(v));
                return v;
            }

            double coordinate(const json &obj, const std::string &path, const char *key) const
            {
                return within(number(obj, path, key), COORDINATE_RANGE, keyOf(path, key));
            }

            double size(const json &obj, const std::string &path, const char *key) const
            {
                return within(positive(number(obj, path, key), keyOf(path, key)), OBSTACLE_SIZE_RANGE,
                              keyOf(path, key));
            }

            /** The element count of \e list, at most \e limit. */
            void checkCount(const json &list, std::size_t limit, const std::string &path, const char *what) const
            {
                if (list.size() > limit)
                    fail(path, "more than " + std::to_string(limit) + " " + what + " (got " +
                                   std::to_string(list.size()) + ")");
            }

            std::string string(const json &j, const std::string &path) const
            {
                if (!j.is_string())
                    fail(path, std::string("must be a string, not ") + j.type_name());
                return j.get<std::string>();
            }

            Eigen::Vector2d point(const json &j, const std::string &path) const
            {
                expectArray(j, path);
                if (j.size() != 2)
                    fail(path, "must be an [x, y] pair (got " + std::to_string(j.size()) + " elements)");
                return {within(number(j[0], indexOf(path, 0)), COORDINATE_RANGE, indexOf(path, 0)),
                        within(number(j[1], indexOf(path, 1)), COORDINATE_RANGE, indexOf(path, 1))};
            }

            Scenario parseRoot(const json &root)
            {
                expectObject(root, "");
                // The version first: a file of another version is expected to have other keys.
                const std::string format = string(required(root, "", "format"), "format");
                if (format != "lastmile.scenario/1")
                    fail("format", "must be \"lastmile.scenario/1\" (got \"" + format + "\")");
                checkKeys(root, "",
                          {"format", "name", "description", "bounds", "vehicle", "start", "goal", "static_obstacles",
                           "moving_obstacles", "sensing", "time_limit"});

                Scenario sc;
                sc.name = root.contains("name") ? string(root.at("name"), "name")
                                                : std::filesystem::path(file_).stem().string();
                if (root.contains("description"))
                    sc.description = string(root.at("description"), "description");
                sc.bounds = parseBounds(required(root, "", "bounds"));
                sc.vehicle = parseVehicle(required(root, "", "vehicle"));
                sc.start = parseStart(required(root, "", "start"), sc.vehicle);
                sc.goal = parseGoal(required(root, "", "goal"));
                checkFootprintInside(sc.start.pose, sc.vehicle, sc.bounds, "start");
                checkFootprintInside(sc.goal.pose, sc.vehicle, sc.bounds, "goal");

                if (root.contains("static_obstacles"))
                {
                    const json &list = root.at("static_obstacles");
                    expectArray(list, "static_obstacles");
                    ObstacleTotals totals;
                    for (std::size_t i = 0; i < list.size(); ++i)
                    {
                        sc.staticObstacles.push_back(parseStaticObstacle(list[i], indexOf("static_obstacles", i)));
                        totals.add(sc.staticObstacles.back(), indexOf("static_obstacles", i), *this);
                    }
                }
                if (root.contains("moving_obstacles"))
                {
                    const json &list = root.at("moving_obstacles");
                    expectArray(list, "moving_obstacles");
                    checkCount(list, MAX_MOVING_OBSTACLES, "moving_obstacles", "moving obstacles");
                    std::size_t waypoints = 0;
                    std::set<std::string> ids;
                    for (std::size_t i = 0; i < list.size(); ++i)
                    {
                        const std::string path = indexOf("moving_obstacles", i);
                        sc.movingObstacles.push_back(parseMovingObstacle(list[i], path));
                        waypoints += sc.movingObstacles.back().trajectory.waypoints().size();
                        if (waypoints > MAX_TOTAL_WAYPOINTS)
                            fail(keyOf(path, "trajectory"), "more than " + std::to_string(MAX_TOTAL_WAYPOINTS) +
                                                                " waypoints in all moving obstacles together");
                        if (!ids.insert(sc.movingObstacles.back().id).second)
                            fail(keyOf(path, "id"), "duplicate id \"" + sc.movingObstacles.back().id + "\"");
                    }
                }
                if (root.contains("sensing"))
                    sc.sensing = parseSensing(root.at("sensing"));
                if (root.contains("time_limit"))
                    sc.timeLimit = within(positive(number(root.at("time_limit"), "time_limit"), "time_limit"),
                                          TIME_LIMIT_RANGE, "time_limit");
                return sc;
            }

            Bounds parseBounds(const json &j) const
            {
                const std::string p = "bounds";
                expectObject(j, p);
                checkKeys(j, p, {"xmin", "ymin", "xmax", "ymax"});
                Bounds b{coordinate(j, p, "xmin"), coordinate(j, p, "ymin"), coordinate(j, p, "xmax"),
                         coordinate(j, p, "ymax")};
                if (!(b.xmin < b.xmax))
                    fail("bounds.xmax", "must be greater than bounds.xmin");
                if (!(b.ymin < b.ymax))
                    fail("bounds.ymax", "must be greater than bounds.ymin");
                if (!BOUNDS_EXTENT_RANGE.contains(b.xmax - b.xmin))
                    fail("bounds.xmax", "the width xmax - xmin " + BOUNDS_EXTENT_RANGE.violation(b.xmax - b.xmin));
                if (!BOUNDS_EXTENT_RANGE.contains(b.ymax - b.ymin))
                    fail("bounds.ymax", "the height ymax - ymin " + BOUNDS_EXTENT_RANGE.violation(b.ymax - b.ymin));
                return b;
            }

            VehicleParams parseVehicle(const json &j) const
            {
                const std::string p = "vehicle";
                expectObject(j, p);
                checkKeys(j, p,
                          {"length", "width", "max_curvature", "max_curvature_rate", "max_speed", "max_accel",
                           "max_reverse_speed"});
                VehicleParams v;
                v.length = within(positive(number(j, p, "length"), keyOf(p, "length")), VEHICLE_LENGTH_RANGE,
                                  keyOf(p, "length"));
                v.width =
                    within(positive(number(j, p, "width"), keyOf(p, "width")), VEHICLE_WIDTH_RANGE, keyOf(p, "width"));
                const std::string kp = keyOf(p, "max_curvature");
                v.maxCurvature = within(positive(number(j, p, "max_curvature"), kp), MAX_CURVATURE_RANGE, kp);
                if (!CURVATURE_LENGTH_PRODUCT_RANGE.contains(v.maxCurvature * v.length))
                    fail(kp, "max_curvature * length " +
                                 CURVATURE_LENGTH_PRODUCT_RANGE.violation(v.maxCurvature * v.length));
                if (j.contains("max_curvature_rate"))
                {
                    const std::string rp = keyOf(p, "max_curvature_rate");
                    v.maxCurvatureRate =
                        within(positive(number(j.at("max_curvature_rate"), rp), rp), MAX_CURVATURE_RATE_RANGE, rp);
                }
                v.maxSpeed = within(positive(number(j, p, "max_speed"), keyOf(p, "max_speed")), MAX_SPEED_RANGE,
                                    keyOf(p, "max_speed"));
                v.maxAccel = within(positive(number(j, p, "max_accel"), keyOf(p, "max_accel")), MAX_ACCEL_RANGE,
                                    keyOf(p, "max_accel"));
                const std::string reverse = keyOf(p, "max_reverse_speed");
                v.maxReverseSpeed = nonNegative(optionalNumber(j, p, "max_reverse_speed", 0.0), reverse);
                if (v.maxReverseSpeed > 0.0) // 0: forward only; a crawl backwards would time out every plan
                    v.maxReverseSpeed = within(v.maxReverseSpeed, MAX_REVERSE_SPEED_RANGE, reverse);
                return v;
            }

            Pose2 pose(const json &j, const std::string &p) const
            {
                return {coordinate(j, p, "x"), coordinate(j, p, "y"), normalizeAngle(number(j, p, "theta"))};
            }

            StartState parseStart(const json &j, const VehicleParams &vehicle) const
            {
                const std::string p = "start";
                expectObject(j, p);
                checkKeys(j, p, {"x", "y", "theta", "kappa", "v"});
                StartState s;
                s.pose = pose(j, p);
                s.kappa = optionalNumber(j, p, "kappa", 0.0);
                if (std::abs(s.kappa) > vehicle.maxCurvature)
                    fail("start.kappa", "|kappa| must not exceed vehicle.max_curvature");
                s.v = nonNegative(optionalNumber(j, p, "v", 0.0), "start.v");
                if (s.v > vehicle.maxSpeed)
                    fail("start.v", "must not exceed vehicle.max_speed");
                return s;
            }

            GoalRegion parseGoal(const json &j) const
            {
                const std::string p = "goal";
                expectObject(j, p);
                checkKeys(j, p, {"x", "y", "theta", "position_tolerance", "heading_tolerance"});
                GoalRegion g;
                g.pose = pose(j, p);
                g.positionTolerance = positive(optionalNumber(j, p, "position_tolerance", g.positionTolerance),
                                               "goal.position_tolerance");
                g.headingTolerance =
                    positive(optionalNumber(j, p, "heading_tolerance", g.headingTolerance), "goal.heading_tolerance");
                if (g.headingTolerance > M_PI)
                    fail("goal.heading_tolerance", "must not exceed pi");
                return g;
            }

            void checkFootprintInside(const Pose2 &pose, const VehicleParams &v, const Bounds &b,
                                      const std::string &path) const
            {
                if (!rectangleInsideBounds(orientedRectangle(pose, v.length, v.width), b))
                    fail(path, "the vehicle footprint (" + formatRoundTrip(v.length) + " m x " +
                                   formatRoundTrip(v.width) + " m rectangle centred on the pose) is not inside bounds");
            }

            StaticObstacle parseStaticObstacle(const json &j, const std::string &p) const
            {
                expectObject(j, p);
                const std::string type = string(required(j, p, "type"), keyOf(p, "type"));
                if (type == "disk")
                {
                    checkKeys(j, p, {"type", "x", "y", "radius"});
                    DiskObstacle d;
                    d.centre = {coordinate(j, p, "x"), coordinate(j, p, "y")};
                    d.radius = size(j, p, "radius");
                    return d;
                }
                if (type == "polygon")
                {
                    checkKeys(j, p, {"type", "vertices"});
                    const std::string vp = keyOf(p, "vertices");
                    const json &list = required(j, p, "vertices");
                    expectArray(list, vp);
                    checkCount(list, MAX_POLYGON_VERTICES, vp, "vertices in one polygon");
                    std::vector<Eigen::Vector2d> ring;
                    for (std::size_t i = 0; i < list.size(); ++i)
                        ring.push_back(point(list[i], indexOf(vp, i)));
                    PolygonObstacle poly;
                    poly.vertices = mergeNearVertices(ring, POLYGON_VERTEX_MERGE_DISTANCE);
                    if (poly.vertices.size() < 3)
                        fail(vp, "a polygon needs at least 3 vertices (got " + std::to_string(ring.size()) +
                                     (poly.vertices.size() == ring.size()
                                          ? ""
                                          : ", " + std::to_string(poly.vertices.size()) +
                                                " after dropping the closing vertex and merging vertices less than "
                                                "1 mm apart") +
                                     ")");
                    if (!isSimplePolygon(poly.vertices))
                        fail(vp, "the polygon is not simple (its edges cross or touch, a vertex repeats, or it has "
                                 "no area)");
                    return poly;
                }
                if (type == "points")
                {
                    checkKeys(j, p, {"type", "radius", "points"});
                    PointsObstacle pts;
                    pts.radius = size(j, p, "radius");
                    const std::string pp = keyOf(p, "points");
                    const json &list = required(j, p, "points");
                    expectArray(list, pp);
                    checkCount(list, MAX_TOTAL_POINTS, pp, "points");
                    for (std::size_t i = 0; i < list.size(); ++i)
                        pts.points.push_back(point(list[i], indexOf(pp, i)));
                    return pts;
                }
                if (type == "occupancy_grid")
                    return j.contains("yaml") ? parseYamlGrid(j, p) : parseImageGrid(j, p);
                fail(keyOf(p, "type"), "unknown obstacle type \"" + type +
                                           "\" (allowed: disk, polygon, points, "
                                           "occupancy_grid)");
            }

            OccupancyGridObstacle parseImageGrid(const json &j, const std::string &p) const
            {
                if (j.contains("unknown"))
                    fail(keyOf(p, "unknown"), "only allowed with \"yaml\" (the image form has no free_thresh: every "
                                              "cell that is not occupied is free)");
                checkKeys(j, p, {"type", "image", "resolution", "origin", "occupied_thresh", "negate"});
                OccupancyGridObstacle g;
                const std::string image = string(required(j, p, "image"), keyOf(p, "image"));
                if (image.empty())
                    fail(keyOf(p, "image"), "must name a PGM file");
                g.imagePath = (std::filesystem::path(baseDir_) / image).string();
                g.resolution = within(positive(number(j, p, "resolution"), keyOf(p, "resolution")),
                                      GRID_RESOLUTION_RANGE, keyOf(p, "resolution"));
                g.origin = point(required(j, p, "origin"), keyOf(p, "origin"));
                g.occupiedThresh = optionalNumber(j, p, "occupied_thresh", g.occupiedThresh);
                if (!(g.occupiedThresh >= 0.0 && g.occupiedThresh < 1.0))
                    fail(keyOf(p, "occupied_thresh"), "must be in [0, 1)");
                if (j.contains("negate"))
                {
                    const json &n = j.at("negate");
                    if (n.is_boolean())
                        g.negate = n.get<bool>();
                    else if (n.is_number_integer() && (n.get<long long>() == 0 || n.get<long long>() == 1))
                        g.negate = n.get<long long>() == 1;
                    else
                        fail(keyOf(p, "negate"), "must be 0, 1, true or false");
                }
                PgmImage img;
                try
                {
                    img = readPgm(g.imagePath);
                }
                catch (const std::exception &e)
                {
                    fail(keyOf(p, "image"), e.what());
                }
                thresholdGrid(img, RosMapMode::Trinary, 0.0, g);
                return g;
            }

            OccupancyGridObstacle parseYamlGrid(const json &j, const std::string &p) const
            {
                for (const char *excluded : {"image", "resolution", "origin", "occupied_thresh", "negate"})
                    if (j.contains(excluded))
                        fail(keyOf(p, excluded), "not allowed together with \"yaml\" (the map YAML file gives it)");
                checkKeys(j, p, {"type", "yaml", "unknown"});
                const std::string yp = keyOf(p, "yaml");
                const std::string yamlName = string(j.at("yaml"), yp);
                if (yamlName.empty())
                    fail(yp, "must name a ROS map YAML file");
                OccupancyGridObstacle g;
                if (j.contains("unknown"))
                {
                    const std::string unknown = string(j.at("unknown"), keyOf(p, "unknown"));
                    if (unknown != "free" && unknown != "occupied")
                        fail(keyOf(p, "unknown"), "must be \"free\" or \"occupied\" (got \"" + unknown + "\")");
                    g.unknownOccupied = unknown == "occupied";
                }
                const std::string yamlPath = (std::filesystem::path(baseDir_) / yamlName).string();
                RosMapYaml map;
                try
                {
                    map = parseRosMapYaml(readInputFile(yamlPath, MAX_MAP_YAML_FILE_BYTES, "map YAML file"));
                }
                catch (const RosMapYamlError &e)
                {
                    fail(yp, "'" + yamlPath + "': " + e.what());
                }
                catch (const std::exception &e)
                {
                    fail(yp, e.what());
                }
                const auto yamlLimit = [&](const char *key, double v, const ValueRange &range)
                {
                    if (!range.contains(v))
                        fail(yp, "'" + yamlPath + "': " + key + ": " + range.violation(v));
                };
                yamlLimit("resolution", map.resolution, GRID_RESOLUTION_RANGE);
                yamlLimit("origin[0]", map.origin.x(), COORDINATE_RANGE);
                yamlLimit("origin[1]", map.origin.y(), COORDINATE_RANGE);
                g.imagePath = (std::filesystem::path(yamlPath).parent_path() / map.image).string();
                g.resolution = map.resolution;
                g.origin = map.origin;
                g.yaw = map.yaw;
                g.occupiedThresh = map.occupiedThresh;
                g.negate = map.negate;
                PgmImage img;
                try
                {
                    img = readPgm(g.imagePath);
                }
                catch (const std::exception &e)
                {
                    fail(yp, "'" + yamlPath + "': image: " + e.what());
                }
                thresholdGrid(img, map.mode, map.freeThresh, g);
                return g;
            }

            ObstacleShape parseShape(const json &j, const std::string &p) const
            {
                expectObject(j, p);
                const std::string type = string(required(j, p, "type"), keyOf(p, "type"));
                ObstacleShape s;
                if (type == "disk")
                {
                    checkKeys(j, p, {"type", "radius"});
                    s.type = ObstacleShape::Type::Disk;
                    s.radius = size(j, p, "radius");
                }
                else if (type == "box")
                {
                    checkKeys(j, p, {"type", "length", "width"});
                    s.type = ObstacleShape::Type::Box;
                    s.length = size(j, p, "length");
                    s.width = size(j, p, "width");
                }
                else
                    fail(keyOf(p, "type"), "unknown shape type \"" + type + "\" (allowed: box, disk)");
                return s;
            }

            MovingObstacle parseMovingObstacle(const json &j, const std::string &p) const
            {
                expectObject(j, p);
                checkKeys(j, p, {"id", "shape", "trajectory"});
                MovingObstacle m;
                m.id = string(required(j, p, "id"), keyOf(p, "id"));
                if (m.id.empty() || m.id.find_first_of(",\"\r\n") != std::string::npos)
                    fail(keyOf(p, "id"), "must be non-empty without commas, quotes or line breaks (it is a CSV field)");
                m.shape = parseShape(required(j, p, "shape"), keyOf(p, "shape"));

                const std::string tp = keyOf(p, "trajectory");
                const json &list = required(j, p, "trajectory");
                expectArray(list, tp);
                if (list.empty())
                    fail(tp, "needs at least one waypoint");
                std::vector<Waypoint> wps;
                std::vector<bool> hasTheta;
                for (std::size_t i = 0; i < list.size(); ++i)
                {
                    const std::string wp = indexOf(tp, i);
                    expectObject(list[i], wp);
                    checkKeys(list[i], wp, {"t", "x", "y", "theta"});
                    Waypoint w;
                    w.t = within(number(list[i], wp, "t"), WAYPOINT_TIME_RANGE, keyOf(wp, "t"));
                    if (i > 0 && !(w.t > wps.back().t))
                        fail(keyOf(wp, "t"), "waypoint times must be strictly increasing (" + formatRoundTrip(w.t) +
                                                 " follows " + formatRoundTrip(wps.back().t) + ")");
                    w.pose.x = coordinate(list[i], wp, "x");
                    w.pose.y = coordinate(list[i], wp, "y");
                    hasTheta.push_back(list[i].contains("theta"));
                    if (hasTheta.back())
                        w.pose.theta = normalizeAngle(number(list[i].at("theta"), keyOf(wp, "theta")));
                    wps.push_back(w);
                }
                resolveHeadings(wps, hasTheta);
                m.trajectory = ScriptedTrajectory(std::move(wps));
                return m;
            }

            /**
             * The format's heading rule for waypoints without "theta": toward the next waypoint at a
             * different position; else from the last earlier waypoint at a different position; else 0.
             */
            static void resolveHeadings(std::vector<Waypoint> &wps, const std::vector<bool> &hasTheta)
            {
                auto differs = [](const Pose2 &a, const Pose2 &b) { return a.x != b.x || a.y != b.y; };
                const std::size_t n = wps.size();
                for (std::size_t i = 0; i < n; ++i)
                {
                    if (hasTheta[i])
                        continue;
                    const Pose2 &here = wps[i].pose;
                    double heading = 0.0;
                    bool found = false;
                    for (std::size_t k = i + 1; k < n && !found; ++k)
                        if (differs(wps[k].pose, here))
                        {
                            heading = std::atan2(wps[k].pose.y - here.y, wps[k].pose.x - here.x);
                            found = true;
                        }
                    for (std::size_t k = i; k-- > 0 && !found;)
                        if (differs(wps[k].pose, here))
                        {
                            heading = std::atan2(here.y - wps[k].pose.y, here.x - wps[k].pose.x);
                            found = true;
                        }
                    wps[i].pose.theta = heading;
                }
            }

            SensingConfig parseSensing(const json &j) const
            {
                const std::string p = "sensing";
                expectObject(j, p);
                checkKeys(j, p, {"rate_hz", "position_noise_std", "seed"});
                SensingConfig s;
                s.rateHz = within(positive(optionalNumber(j, p, "rate_hz", s.rateHz), "sensing.rate_hz"),
                                  SENSING_RATE_RANGE, "sensing.rate_hz");
                s.positionNoiseStd = within(nonNegative(optionalNumber(j, p, "position_noise_std", s.positionNoiseStd),
                                                        "sensing.position_noise_std"),
                                            POSITION_NOISE_RANGE, "sensing.position_noise_std");
                if (j.contains("seed"))
                {
                    const json &seed = j.at("seed");
                    if (!seed.is_number_unsigned())
                        fail("sensing.seed",
                             std::string("must be a non-negative integer, not ") +
                                 (seed.is_number() ? "a negative or fractional number" : seed.type_name()));
                    s.seed = seed.get<std::uint64_t>();
                }
                return s;
            }

            /** Sizes summed over the static obstacles, each against its limit for the whole scenario. */
            struct ObstacleTotals
            {
                std::size_t polygonVertices{0};
                std::size_t points{0};
                std::size_t occupiedCells{0};

                void add(const StaticObstacle &o, const std::string &path, const ScenarioParser &parser)
                {
                    if (const auto *poly = std::get_if<PolygonObstacle>(&o))
                        check(polygonVertices += poly->vertices.size(), MAX_TOTAL_POLYGON_VERTICES, path,
                              "polygon vertices", parser);
                    else if (const auto *pts = std::get_if<PointsObstacle>(&o))
                        check(points += pts->points.size(), MAX_TOTAL_POINTS, path, "points", parser);
                    else if (const auto *grid = std::get_if<OccupancyGridObstacle>(&o))
                        check(occupiedCells += static_cast<std::size_t>(
                                  std::count(grid->occupied.begin(), grid->occupied.end(), std::uint8_t{1})),
                              MAX_TOTAL_OCCUPIED_CELLS, path, "occupied grid cells", parser);
                }

                static void check(std::size_t total, std::size_t limit, const std::string &path, const char *what,
                                  const ScenarioParser &parser)
                {
                    if (total > limit)
                        parser.fail(path, "more than " + std::to_string(limit) + " " + what +
                                              " in all static obstacles together");
                }
            };

            std::string file_;
            std::string baseDir_;
        };
    } // namespace

    ScenarioError::ScenarioError(std::string file, std::string keyPath, std::string reason)
        : std::runtime_error(composeMessage(file, keyPath, reason)), file_(std::move(file)),
          keyPath_(std::move(keyPath)), reason_(std::move(reason))
    {
    }

    Scenario parseScenario(const std::string &jsonText, const std::string &sourceName, const std::string &baseDir)
    {
        return ScenarioParser(sourceName, baseDir).parse(jsonText);
    }

    Scenario loadScenario(const std::string &path)
    {
        std::string text;
        try
        {
            text = readInputFile(path, MAX_SCENARIO_FILE_BYTES, "scenario file");
        }
        catch (const InputFileError &e)
        {
            throw ScenarioError(path, "",
                                e.kind() == InputFileError::Kind::IsDirectory ? "is a directory, not a scenario file"
                                : e.kind() == InputFileError::Kind::TooLarge
                                    ? "cannot read the file: " + e.reason()
                                    : "cannot read the file (missing or not readable)");
        }
        return parseScenario(text, path, std::filesystem::path(path).parent_path().string());
    }
} // namespace lastmile
