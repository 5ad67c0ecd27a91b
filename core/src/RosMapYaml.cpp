#include "lastmile/core/RosMapYaml.h"

#include <cmath>
#include <set>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace lastmile
{
    namespace
    {
        /**
         * Nesting openers allowed in a map YAML: a flat map needs one (origin's list). yaml-cpp parses
         * nesting recursively, so a file of thousands of "[" or "- " would exhaust the stack before it
         * could be rejected as the wrong shape.
         */
        constexpr int MAX_NESTING_OPENERS = 64;

        [[noreturn]] void fail(const std::string &key, const std::string &reason)
        {
            throw RosMapYamlError(key, reason);
        }

        void checkNesting(const std::string &text)
        {
            int openers = 0;
            for (std::size_t i = 0; i < text.size(); ++i)
            {
                const char c = text[i];
                const bool blockEntry =
                    (c == '-' || c == '?') && (i + 1 == text.size() || text[i + 1] == ' ' || text[i + 1] == '\n' ||
                                               text[i + 1] == '\t' || text[i + 1] == '\r');
                if ((c == '[' || c == '{' || blockEntry) && ++openers > MAX_NESTING_OPENERS)
                    fail("", "not a ROS map YAML file (more than " + std::to_string(MAX_NESTING_OPENERS) +
                                 " lists or maps in it; the file is a flat map)");
            }
        }

        std::string scalar(const YAML::Node &node, const std::string &key)
        {
            if (!node.IsScalar())
                fail(key, "must be a single value");
            return node.Scalar();
        }

        double number(const YAML::Node &node, const std::string &key)
        {
            const std::string text = scalar(node, key);
            double v = 0.0;
            try
            {
                v = node.as<double>();
            }
            catch (const YAML::Exception &)
            {
                fail(key, "must be a number (got \"" + text + "\")");
            }
            if (!std::isfinite(v))
                fail(key, "must be a finite number (got \"" + text + "\")");
            return v;
        }

        double threshold(const YAML::Node &node, const std::string &key)
        {
            const double v = number(node, key);
            if (!(v >= 0.0 && v < 1.0))
                fail(key, "must be in [0, 1)");
            return v;
        }

        bool flag(const YAML::Node &node, const std::string &key)
        {
            const std::string v = scalar(node, key);
            if (v == "0" || v == "false")
                return false;
            if (v == "1" || v == "true")
                return true;
            fail(key, "must be 0, 1, true or false (got \"" + v + "\")");
        }

        RosMapMode mode(const YAML::Node &node)
        {
            const std::string v = scalar(node, "mode");
            if (v == "trinary")
                return RosMapMode::Trinary;
            if (v == "scale")
                return RosMapMode::Scale;
            if (v == "raw")
                return RosMapMode::Raw;
            fail("mode", "must be trinary, scale or raw (got \"" + v + "\")");
        }

        void readOrigin(const YAML::Node &node, RosMapYaml &map)
        {
            if (!node.IsSequence() || node.size() != 3)
                fail("origin", "must be a list [x, y, yaw]");
            const YAML::Node x = node[0], y = node[1], yaw = node[2];
            map.origin = {number(x, "origin[0]"), number(y, "origin[1]")};
            map.yaw = number(yaw, "origin[2]");
        }

        YAML::Node load(const std::string &text)
        {
            checkNesting(text);
            try
            {
                return YAML::Load(text);
            }
            catch (const YAML::Exception &e)
            {
                fail("", std::string("not valid YAML: ") + e.what());
            }
        }
    } // namespace

    RosMapYamlError::RosMapYamlError(std::string key, const std::string &reason)
        : std::runtime_error(key.empty() ? reason : key + ": " + reason), key_(std::move(key))
    {
    }

    RosMapYaml parseRosMapYaml(const std::string &text)
    {
        const YAML::Node root = load(text);
        if (!root.IsMap())
            fail("", "not a ROS map YAML file (it must be a map of keys such as image and resolution)");
        RosMapYaml map;
        std::set<std::string> seen;
        for (auto it = root.begin(); it != root.end(); ++it)
        {
            const YAML::Node keyNode = it->first;
            if (!keyNode.IsScalar())
                fail("", "a key must be a plain name");
            const std::string key = keyNode.Scalar();
            if (!seen.insert(key).second)
                fail(key, "duplicate key");
            const YAML::Node value = it->second;
            if (key == "image")
            {
                map.image = scalar(value, key);
                if (map.image.empty())
                    fail(key, "must name a PGM file");
            }
            else if (key == "resolution")
            {
                map.resolution = number(value, key);
                if (!(map.resolution > 0.0))
                    fail(key, "must be positive");
            }
            else if (key == "origin")
                readOrigin(value, map);
            else if (key == "occupied_thresh")
                map.occupiedThresh = threshold(value, key);
            else if (key == "free_thresh")
                map.freeThresh = threshold(value, key);
            else if (key == "negate")
                map.negate = flag(value, key);
            else if (key == "mode")
                map.mode = mode(value);
            else
                fail(key, "unknown key (allowed: image, resolution, origin, occupied_thresh, free_thresh, negate, "
                          "mode)");
        }
        for (const char *key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate"})
            if (!seen.count(key))
                fail(key, "missing required key (ROS map_server requires it too)");
        if (map.freeThresh > map.occupiedThresh)
            fail("free_thresh", "must not exceed occupied_thresh");
        return map;
    }
} // namespace lastmile
