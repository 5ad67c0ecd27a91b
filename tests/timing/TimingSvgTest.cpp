// The Fig. 7 picture: drawn for a known timing, it must be well-formed XML (checked by a tiny
// independent tag parser) with one timestamp marker per node, shaded collisions and one chosen band
// per segment; a result without a timing still draws.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "TimingSvg.h"
#include "TimingTestSupport.h"
#include "lastmile/timing/TimingPlanner.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    /** Tag names must nest and close; attribute values must be quoted. Returns "" when fine. */
    std::string xmlProblem(const std::string &doc)
    {
        std::vector<std::string> open;
        std::size_t pos = 0;
        while ((pos = doc.find('<', pos)) != std::string::npos)
        {
            const std::size_t end = doc.find('>', pos);
            if (end == std::string::npos)
                return "unterminated tag at " + std::to_string(pos);
            std::string tag = doc.substr(pos + 1, end - pos - 1);
            pos = end + 1;
            if (tag.empty())
                return "empty tag";
            if (tag[0] == '?' || tag[0] == '!')
                continue; // declaration or comment
            // Quotes must pair up inside the tag.
            std::size_t single = 0, dbl = 0;
            for (char ch : tag)
            {
                single += ch == '\'' ? 1 : 0;
                dbl += ch == '"' ? 1 : 0;
            }
            if (single % 2 != 0 || dbl % 2 != 0)
                return "unbalanced quotes in <" + tag + ">";
            // No attribute may appear twice (a real XML parser rejects that).
            std::vector<std::string> names;
            for (std::size_t eq = tag.find('='); eq != std::string::npos; eq = tag.find('=', eq + 1))
            {
                std::size_t b = eq;
                while (b > 0 && tag[b - 1] != ' ' && tag[b - 1] != '\n')
                    --b;
                const std::string name = tag.substr(b, eq - b);
                if (std::find(names.begin(), names.end(), name) != names.end())
                    return "attribute " + name + " repeated in <" + tag.substr(0, 40) + "...>";
                names.push_back(name);
                // Skip the quoted value (it may contain '=').
                const char quote = tag[eq + 1];
                eq = tag.find(quote, eq + 2);
                if (eq == std::string::npos)
                    return "unterminated attribute value";
            }
            if (tag[0] == '/')
            {
                const std::string name = tag.substr(1);
                if (open.empty() || open.back() != name)
                    return "closing </" + name + "> does not match " + (open.empty() ? "nothing" : open.back());
                open.pop_back();
                continue;
            }
            if (tag.back() == '/')
                continue; // self-closing
            open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
        }
        if (!open.empty())
            return "unclosed <" + open.back() + ">";
        return {};
    }

    std::size_t countOf(const std::string &doc, const std::string &needle)
    {
        std::size_t count = 0;
        for (std::size_t p = doc.find(needle); p != std::string::npos; p = doc.find(needle, p + 1))
            ++count;
        return count;
    }
} // namespace

TEST(TimingSvg, DrawsAWellFormedFigureWithOneMarkerPerNode)
{
    const GeometricPath path = straightPath(14, 1.0);
    // A disk crossing node 8 at t = 4 s: the car must yield, so some node has a collision interval.
    const ObstacleList obstacles{crossingObstacle(path, 8, 4.0, 1.5, ObstacleShape::disk(0.5))};
    TimingOptions options;
    options.horizon = 30.0;
    options.nodeIntervals = true; // the picture shades every node's collision intervals
    const TimingPlanner planner(testVehicle(), options);
    const TimingResult res = planner.plan(path, {}, obstacles);
    ASSERT_TRUE(res.ok()) << res.message;

    const std::string svg = viz::drawTimingSvg(res, path, {testVehicle().maxSpeed, testVehicle().maxAccel});
    EXPECT_EQ(xmlProblem(svg), "");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    if (const char *out = std::getenv("LASTMILE_TIMING_SVG")) // for eyes: write the picture
        std::ofstream(out) << svg;
    EXPECT_EQ(countOf(svg, "class='timestamp'"), path.size());
    EXPECT_EQ(countOf(svg, "class='chosen'"), path.size() - 1);
    EXPECT_GT(countOf(svg, "class='collision'"), 0u);
    EXPECT_EQ(countOf(svg, "stroke-dasharray='6,4'"), 3u); // vmax and +-amax
    EXPECT_EQ(countOf(svg, "class='wait'"), 0u);           // it departs at the start time
}

TEST(TimingSvg, AWaitAtTheStartIsALineAtNodeZero)
{
    const GeometricPath path = straightPath(14, 1.0);
    // A disk crossing the first segment (not the start pose) until about 3.2 s: the car waits at the start.
    const ObstacleList obstacles{crossingObstacle(path, 3, 2.0, 1.0, ObstacleShape::disk(0.3))};
    TimingOptions options;
    options.nodeIntervals = true;
    const TimingResult res = TimingPlanner(testVehicle(), options).plan(path, {}, obstacles);
    ASSERT_TRUE(res.ok()) << res.message;
    ASSERT_GT(res.departureTime, res.startTime);
    const std::string svg = viz::drawTimingSvg(res, path, {testVehicle().maxSpeed, testVehicle().maxAccel});
    EXPECT_EQ(xmlProblem(svg), "");
    EXPECT_EQ(countOf(svg, "class='wait'"), 1u);
    EXPECT_EQ(countOf(svg, "class='timestamp'"), path.size());
}

TEST(TimingSvg, ResultWithoutTimingStillDraws)
{
    const GeometricPath path = straightPath(5, 1.0);
    TimingResult res; // InvalidInput, nothing timed
    res.message = "bad <input> & more";
    const std::string svg = viz::drawTimingSvg(res, path, {3.0, 1.0});
    EXPECT_EQ(xmlProblem(svg), "");
    EXPECT_EQ(countOf(svg, "class='timestamp'"), 0u);
    EXPECT_NE(svg.find("bad &lt;input&gt; &amp; more"), std::string::npos);
}
