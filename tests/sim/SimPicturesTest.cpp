// Pictures and summaries of the closed loop: box-plot statistics against hand-computed cases, the
// SVGs well-formed with the expected elements, plotted profile values equal to the data drawn, and
// `lastmile simulate --runs 2` writing consistent summary files.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/TestTempDir.h"
#include "BoxPlotSvg.h"
#include "Commands.h"
#include "PlanSvg.h"
#include "PlotPanel.h"
#include "PngExport.h"
#include "ProfileSvg.h"
#include "SampleStatistics.h"
#include "StaticObstacleSvg.h"
#include "SvgCanvas.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/core/Trajectory.h"
#include "sim/RunFolder.h"
#include "sim/RunSummary.h"

using namespace lastmile;

namespace
{
    struct Element
    {
        std::string name;
        std::map<std::string, std::string> attributes;
    };

    /**
     * A small XML well-formedness checker: declaration, nested elements with quoted unique attributes,
     * balanced tags, only the five predefined entities in text and attributes. Fails the test (and
     * returns what it read so far) on the first error.
     */
    std::vector<Element> parseXml(const std::string &doc)
    {
        std::vector<Element> elements;
        std::vector<std::string> open;
        const auto entitiesOk = [](const std::string &s)
        {
            for (std::size_t i = s.find('&'); i != std::string::npos; i = s.find('&', i + 1))
            {
                const std::size_t end = s.find(';', i);
                if (end == std::string::npos)
                    return false;
                const std::string e = s.substr(i + 1, end - i - 1);
                if (e != "amp" && e != "lt" && e != "gt" && e != "apos" && e != "quot")
                    return false;
            }
            return true;
        };
        std::size_t i = 0;
        if (doc.rfind("<?xml", 0) == 0)
            i = doc.find("?>") + 2;
        bool sawRoot = false;
        while (i < doc.size())
        {
            const std::size_t lt = doc.find('<', i);
            const std::string text = doc.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
            EXPECT_TRUE(entitiesOk(text)) << "bad entity in text near " << i;
            EXPECT_EQ(text.find('>'), std::string::npos) << "stray '>' near " << i;
            if (lt == std::string::npos)
                break;
            EXPECT_TRUE(open.size() > 0 || text.find_first_not_of(" \n\t") == std::string::npos)
                << "text outside the root";
            const std::size_t gt = doc.find('>', lt);
            if (gt == std::string::npos)
            {
                ADD_FAILURE() << "unterminated tag at " << lt;
                return elements;
            }
            std::string tag = doc.substr(lt + 1, gt - lt - 1);
            i = gt + 1;
            if (!tag.empty() && tag[0] == '/')
            {
                const std::string name = tag.substr(1);
                if (open.empty() || open.back() != name)
                {
                    ADD_FAILURE() << "closing </" << name << "> does not match";
                    return elements;
                }
                open.pop_back();
                continue;
            }
            const bool selfClosing = !tag.empty() && tag.back() == '/';
            if (selfClosing)
                tag.pop_back();
            Element el;
            std::size_t p = tag.find_first_of(" \n\t");
            el.name = tag.substr(0, p);
            if (el.name.empty() || !std::isalpha(static_cast<unsigned char>(el.name[0])))
            {
                ADD_FAILURE() << "bad element name '" << el.name << "'";
                return elements;
            }
            while (p != std::string::npos && (p = tag.find_first_not_of(" \n\t", p)) != std::string::npos)
            {
                const std::size_t eq = tag.find('=', p);
                if (eq == std::string::npos || eq + 1 >= tag.size() || (tag[eq + 1] != '\'' && tag[eq + 1] != '"'))
                {
                    ADD_FAILURE() << "unquoted attribute in <" << el.name << ">";
                    return elements;
                }
                const std::string key = tag.substr(p, eq - p);
                const std::size_t close = tag.find(tag[eq + 1], eq + 2);
                if (close == std::string::npos)
                {
                    ADD_FAILURE() << "unterminated attribute " << key;
                    return elements;
                }
                const std::string value = tag.substr(eq + 2, close - eq - 2);
                EXPECT_TRUE(entitiesOk(value) && value.find('<') == std::string::npos) << key << "=" << value;
                EXPECT_TRUE(el.attributes.emplace(key, value).second) << "duplicate attribute " << key;
                p = close + 1;
            }
            EXPECT_FALSE(sawRoot && open.empty()) << "second root element <" << el.name << ">";
            sawRoot = true;
            elements.push_back(el);
            if (!selfClosing)
                open.push_back(el.name);
        }
        EXPECT_TRUE(open.empty()) << "unclosed elements, first <" << (open.empty() ? "" : open.front()) << ">";
        EXPECT_TRUE(sawRoot);
        return elements;
    }

    /** The elements named \e name filled with \e fill (the canvas' background is another rect). */
    std::vector<Element> withNameAndFill(const std::vector<Element> &all, const std::string &name,
                                         const std::string &fill)
    {
        std::vector<Element> out;
        std::copy_if(all.begin(), all.end(), std::back_inserter(out),
                     [&](const Element &e)
                     { return e.name == name && e.attributes.count("fill") && e.attributes.at("fill") == fill; });
        return out;
    }

    std::vector<Element> withClass(const std::vector<Element> &all, const std::string &cls)
    {
        std::vector<Element> out;
        for (const Element &e : all)
        {
            const auto it = e.attributes.find("class");
            if (it != e.attributes.end() && it->second == cls)
                out.push_back(e);
        }
        return out;
    }

    std::vector<Eigen::Vector2d> points(const Element &polyline)
    {
        std::vector<Eigen::Vector2d> pts;
        std::istringstream in(polyline.attributes.at("points"));
        std::string pair;
        while (in >> pair)
        {
            const std::size_t comma = pair.find(',');
            pts.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
        }
        return pts;
    }

    double attr(const Element &e, const std::string &key)
    {
        return std::stod(e.attributes.at(key));
    }

    /** Data value of a pixel y in a panel of the profile figure (inverse of the layout's mapping). */
    double valueAtPixelY(const viz::ProfileLayout &layout, const viz::PlotPanel &panel, double py)
    {
        const double figureY = layout.height - py / layout.pixelsPerUnit;
        return panel.y0 + (figureY - panel.bottom) / panel.h * (panel.y1 - panel.y0);
    }

    std::string scenarioFile(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/" + name + ".json";
    }
} // namespace

TEST(XmlChecker, RejectsMalformedDocuments)
{
    EXPECT_NONFATAL_FAILURE(parseXml("<svg><a></svg>"), "does not match");
    EXPECT_NONFATAL_FAILURE(parseXml("<svg><a x=1/></svg>"), "unquoted");
    EXPECT_NONFATAL_FAILURE(parseXml("<svg><text>a & b</text></svg>"), "bad entity");
    EXPECT_NONFATAL_FAILURE(parseXml("<svg><g>"), "unclosed");
    EXPECT_NONFATAL_FAILURE(parseXml("<svg a='1' a='2'/>"), "duplicate");
    EXPECT_EQ(parseXml("<?xml version='1.0'?>\n<svg><g class='x'/><text>&lt;ok&gt;</text></svg>\n").size(), 3u);
}

TEST(SampleStatistics, QuartilesWhiskersOutliersHandComputed)
{
    // 1..10 and 100: type-7 positions q (n - 1) = 2.5, 5, 7.5 -> q1 3.5, median 6, q3 8.5; IQR 5,
    // fences -4 and 16: 100 is the one outlier, the whiskers end at 1 and 10.
    std::vector<double> v{100, 7, 3, 1, 9, 2, 10, 5, 4, 8, 6};
    const viz::BoxStats b = viz::boxStats(v);
    EXPECT_EQ(b.n, 11u);
    EXPECT_DOUBLE_EQ(b.q1, 3.5);
    EXPECT_DOUBLE_EQ(b.median, 6.0);
    EXPECT_DOUBLE_EQ(b.q3, 8.5);
    EXPECT_DOUBLE_EQ(b.whiskerLow, 1.0);
    EXPECT_DOUBLE_EQ(b.whiskerHigh, 10.0);
    EXPECT_DOUBLE_EQ(b.min, 1.0);
    EXPECT_DOUBLE_EQ(b.max, 100.0);
    ASSERT_EQ(b.outliers.size(), 1u);
    EXPECT_DOUBLE_EQ(b.outliers[0], 100.0);
    // Even count 1..4: q1 at position 0.75 -> 1.75, median 2.5, q3 3.25; no outliers.
    const viz::BoxStats c = viz::boxStats({4, 1, 3, 2});
    EXPECT_DOUBLE_EQ(c.q1, 1.75);
    EXPECT_DOUBLE_EQ(c.median, 2.5);
    EXPECT_DOUBLE_EQ(c.q3, 3.25);
    EXPECT_TRUE(c.outliers.empty());
    EXPECT_DOUBLE_EQ(viz::quantile({4, 1, 3, 2}, 0.9), 3.7);
    // Nearest rank on 1..100: p99 is 99, p50 is 50, p100 the max.
    std::vector<double> h;
    for (int k = 100; k >= 1; --k)
        h.push_back(k);
    EXPECT_DOUBLE_EQ(viz::nearestRankPercentile(h, 0.99), 99.0);
    EXPECT_DOUBLE_EQ(viz::nearestRankPercentile(h, 0.5), 50.0);
    EXPECT_DOUBLE_EQ(viz::nearestRankPercentile(h, 1.0), 100.0);
    // One value and no value.
    const viz::BoxStats one = viz::boxStats({2.5});
    EXPECT_DOUBLE_EQ(one.q1, 2.5);
    EXPECT_DOUBLE_EQ(one.whiskerHigh, 2.5);
    EXPECT_EQ(viz::boxStats({}).n, 0u);
    EXPECT_TRUE(std::isnan(viz::quantile({}, 0.5)));
    EXPECT_TRUE(std::isnan(viz::nearestRankPercentile({}, 0.99)));
}

TEST(SampleStatistics, BoxStatsPropertiesOverSeeds)
{
    for (unsigned seed = 1; seed <= 40; ++seed)
    {
        std::mt19937_64 rng(seed);
        std::lognormal_distribution<double> dist(0.0, 0.8); // skewed: outliers on the high side
        std::vector<double> v(5 + rng() % 60);
        for (double &x : v)
            x = dist(rng);
        const viz::BoxStats b = viz::boxStats(v);
        std::vector<double> s = v;
        std::sort(s.begin(), s.end());
        // Type 7 hits order statistics exactly at q = k / (n - 1).
        const std::size_t k = rng() % s.size();
        EXPECT_DOUBLE_EQ(viz::quantile(v, static_cast<double>(k) / static_cast<double>(s.size() - 1)), s[k]);
        const double iqr = b.q3 - b.q1;
        // Brute force: the whiskers are the extreme data values inside the fences, the rest are outliers.
        double lo = INFINITY, hi = -INFINITY;
        std::size_t outside = 0;
        for (double x : s)
        {
            if (x < b.q1 - 1.5 * iqr || x > b.q3 + 1.5 * iqr)
                ++outside;
            else
                lo = std::min(lo, x), hi = std::max(hi, x);
        }
        EXPECT_EQ(b.outliers.size(), outside) << "seed " << seed;
        EXPECT_DOUBLE_EQ(b.whiskerLow, lo) << "seed " << seed;
        EXPECT_DOUBLE_EQ(b.whiskerHigh, hi) << "seed " << seed;
        EXPECT_LE(b.q1, b.median);
        EXPECT_LE(b.median, b.q3);
        EXPECT_DOUBLE_EQ(b.min, s.front());
        EXPECT_DOUBLE_EQ(b.max, s.back());
    }
}

TEST(BoxPlotSvg, OneBoxPerGroupMedianInsideBox)
{
    const viz::BoxPanel time{"total time (s)", {{"C", {30, 31, 32, 35, 50}}, {"O", {54, 55}}, {"B", {}}}};
    const viz::BoxPanel length{"path length (m)", {{"C", {46, 47}}, {"O", {62}}, {"B", {}}}};
    const std::string svg = viz::drawBoxPlotSvg({time, length}, 2, "test & <title>");
    const std::vector<Element> all = parseXml(svg);
    const std::vector<Element> boxes = withClass(all, "box"), medians = withClass(all, "median");
    ASSERT_EQ(boxes.size(), 4u); // the empty group "B" has none
    ASSERT_EQ(medians.size(), 4u);
    EXPECT_EQ(withClass(all, "whisker").size(), 4u * 4u);
    // 50 is beyond q3 + 1.5 IQR (q1 31, q3 35): the one outlier.
    EXPECT_EQ(withClass(all, "outlier").size(), 1u);
    for (std::size_t k = 0; k < boxes.size(); ++k)
    {
        const double y = attr(boxes[k], "y"), h = attr(boxes[k], "height"), my = attr(medians[k], "y1");
        EXPECT_GE(my, y - 1e-9);
        EXPECT_LE(my, y + h + 1e-9);
        EXPECT_GE(attr(medians[k], "x1"), attr(boxes[k], "x") - 1e-9);
    }
    EXPECT_NE(svg.find("no data"), std::string::npos);
    EXPECT_NE(svg.find("test &amp; &lt;title&gt;"), std::string::npos);
}

TEST(BoxPlotSvg, ValuesEqualUpToRoundingGetABoxAndAFewTicks)
{
    // Two runs of the same length but for the last bits: a tick step below the values' resolution
    // once made niceTicks() loop for ever (it ran out of memory).
    const double length = 45.123456789;
    const viz::BoxPanel panel{"path length (m)", {{"P", {length, std::nextafter(length, 100.0)}}}};
    const std::vector<Element> all = parseXml(viz::drawBoxPlotSvg({panel}, 1, "equal"));
    EXPECT_EQ(withClass(all, "box").size(), 1u);
    for (const auto &[lo, hi] : {std::pair{length, std::nextafter(length, 100.0)}, std::pair{1e300, 1.0000001e300},
                                 std::pair{-1e-300, 1e-300}})
    {
        const std::vector<double> ticks = viz::niceTicks(lo, hi, 5);
        EXPECT_GE(ticks.size(), 1u) << lo;
        EXPECT_LE(ticks.size(), 21u) << lo;
    }
    EXPECT_EQ(viz::niceTicks(0.0, 10.0, 5), (std::vector<double>{0.0, 2.0, 4.0, 6.0, 8.0, 10.0}));
}

TEST(ProfileSvg, PlottedValuesEqualTheTrace)
{
    // Closed-form trace: v = 1.5 + sin t (max 2.5 at t = pi / 2), a = cos t (min -1 at t = pi).
    Trajectory trace;
    for (int k = 0; k <= 800; ++k)
    {
        TrajectorySample r;
        r.t = 0.01 * k;
        r.v = 1.5 + std::sin(r.t);
        r.a = std::cos(r.t);
        trace.push_back(r);
    }
    const std::string svg = viz::drawProfileSvg(trace, {3.0, 1.0}, "profile");
    const std::vector<Element> all = parseXml(svg);
    const std::vector<Element> speed = withClass(all, "speed"), accel = withClass(all, "accel");
    ASSERT_EQ(speed.size(), 1u);
    ASSERT_EQ(accel.size(), 1u);
    const viz::ProfileLayout layout = viz::profileLayout(trace, {3.0, 1.0});
    const std::vector<Eigen::Vector2d> vs = points(speed[0]), as = points(accel[0]);
    ASSERT_EQ(vs.size(), trace.size());
    ASSERT_EQ(as.size(), trace.size());
    double vMax = -INFINITY, aMin = INFINITY;
    for (std::size_t i = 0; i < vs.size(); ++i)
    {
        vMax = std::max(vMax, valueAtPixelY(layout, layout.panels.speed, vs[i].y()));
        aMin = std::min(aMin, valueAtPixelY(layout, layout.panels.accel, as[i].y()));
    }
    // Pixel coordinates carry 2 decimals: about 1e-3 m/s at this scale.
    EXPECT_NEAR(vMax, 2.5, 2e-3);
    EXPECT_NEAR(aMin, -1.0, 2e-3);
    // Limits dashed: max_speed, +-max_accel.
    std::size_t dashed = 0;
    for (const Element &e : all)
        dashed += e.name == "line" && e.attributes.count("stroke-dasharray");
    EXPECT_EQ(dashed, 3u);
}

// A car that may reverse: the speed axis goes down to -1.1 max_reverse_speed, so a reversing speed
// is plotted at its value; the reverse limit is a fourth dashed line. Control: the same trace with a
// forward-only axis clamps the negative speeds to the panel's 0.
TEST(ProfileSvg, ReversingSpeedsArePlottedBelowZero)
{
    // v = 0.5 + 1.5 sin t: min -1 at t = 3 pi / 2.
    Trajectory trace;
    for (int k = 0; k <= 800; ++k)
    {
        TrajectorySample r;
        r.t = 0.01 * k;
        r.v = 0.5 + 1.5 * std::sin(r.t);
        trace.push_back(r);
    }
    const auto lowestPlottedSpeed = [&](const viz::ProfileLimits &limits, std::size_t &dashed)
    {
        const std::vector<Element> all = parseXml(viz::drawProfileSvg(trace, limits, "profile"));
        const viz::ProfileLayout layout = viz::profileLayout(trace, limits);
        double vMin = INFINITY;
        for (const Eigen::Vector2d &p : points(withClass(all, "speed").at(0)))
            vMin = std::min(vMin, valueAtPixelY(layout, layout.panels.speed, p.y()));
        dashed = 0;
        for (const Element &e : all)
            dashed += e.name == "line" && e.attributes.count("stroke-dasharray");
        return vMin;
    };
    std::size_t dashed = 0;
    EXPECT_NEAR(lowestPlottedSpeed({3.0, 1.0, 1.5}, dashed), -1.0, 2e-3);
    EXPECT_EQ(dashed, 4u); // max_speed, -max_reverse_speed, +-max_accel
    EXPECT_NEAR(lowestPlottedSpeed({3.0, 1.0, 0.0}, dashed), 0.0, 2e-3);
    EXPECT_EQ(dashed, 3u);
}

// A path forward 3 nodes, reversed 3, forward again: three stretches sharing their cusp nodes (2 and
// 4). The last node's flag is not a direction (nothing follows it), so it makes no cusp.
TEST(PlanSvg, DirectionStretchesSplitAtCuspsOnly)
{
    GeometricPath path;
    const bool flags[] = {false, false, true, true, false, false, true};
    for (int i = 0; i < 7; ++i)
    {
        PathNode n;
        n.pose = {static_cast<double>(i), 0.0, 0.0};
        n.reverse = flags[i];
        path.push_back(n);
    }
    const std::vector<viz::DirectionStretch> d = viz::directionStretches(path);
    ASSERT_EQ(d.size(), 3u);
    const std::vector<std::vector<double>> xs{{0, 1, 2}, {2, 3, 4}, {4, 5, 6}};
    for (std::size_t k = 0; k < 3; ++k)
    {
        EXPECT_EQ(d[k].reverse, k == 1);
        ASSERT_EQ(d[k].points.size(), xs[k].size());
        for (std::size_t j = 0; j < xs[k].size(); ++j)
            EXPECT_EQ(d[k].points[j].x(), xs[k][j]);
    }
    for (PathNode &n : path)
        n.reverse = false;
    EXPECT_EQ(viz::directionStretches(path).size(), 1u);
    EXPECT_TRUE(viz::directionStretches({}).empty());
}

// A grid turned by its yaw is drawn turned: the one occupied cell of a grid at yaw pi/2 about the
// origin covers x in [-1, 0], y in [0, 1] (the cell's corners turned by hand: (x, y) -> (-y, x)).
// Control: the same grid at yaw 0 is drawn as the axis-aligned rectangle [0, 1] x [0, 1].
TEST(StaticObstacleSvg, TurnedGridCellsAreDrawnTurned)
{
    OccupancyGridObstacle grid;
    grid.resolution = 1.0;
    grid.cols = 2;
    grid.rows = 1;
    grid.occupied = {1, 0};
    grid.yaw = M_PI / 2.0;
    const auto drawn = [](const StaticObstacle &o)
    {
        viz::SvgCanvas canvas(-3.0, -3.0, 3.0, 3.0, 600.0);
        viz::drawStaticObstacle(canvas, o, "", "fill='#000'");
        return canvas.str();
    };
    const auto expected = [](const std::vector<Eigen::Vector2d> &corners)
    {
        viz::SvgCanvas canvas(-3.0, -3.0, 3.0, 3.0, 600.0);
        canvas.polygon(corners, "fill='#000'");
        return canvas.str();
    };
    EXPECT_EQ(drawn(grid), expected({{0.0, 0.0}, {0.0, 1.0}, {-1.0, 1.0}, {-1.0, 0.0}}));

    grid.yaw = 0.0;
    viz::SvgCanvas aligned(-3.0, -3.0, 3.0, 3.0, 600.0);
    aligned.rect(0.0, 0.0, 1.0, 1.0, "fill='#000'");
    EXPECT_EQ(drawn(grid), aligned.str());
    EXPECT_NE(drawn(grid), expected({{0.0, 0.0}, {0.0, 1.0}, {-1.0, 1.0}, {-1.0, 0.0}}));
}

// A grid is drawn as few rectangles that cover exactly its occupied cells: every cell centre is
// inside exactly one drawn rectangle when the cell is occupied and inside none when it is free
// (brute force over all cells of a seeded random grid). A full 300 x 300 grid is one element.
TEST(StaticObstacleSvg, GridCellsAreDrawnAsCoveringRectangles)
{
    OccupancyGridObstacle grid;
    grid.resolution = 0.5;
    grid.cols = 60;
    grid.rows = 40;
    std::mt19937_64 rng(7);
    grid.occupied.resize(static_cast<std::size_t>(grid.cols * grid.rows));
    for (auto &cell : grid.occupied)
        cell = (rng() % 3) == 0;
    viz::SvgCanvas canvas(0.0, 0.0, 30.0, 20.0, 600.0);
    viz::drawStaticObstacle(canvas, grid, "", "fill='#000'");
    const std::vector<Element> rects = withNameAndFill(parseXml(canvas.str()), "rect", "#000");
    std::size_t occupiedCells = 0;
    for (int row = 0; row < grid.rows; ++row)
        for (int col = 0; col < grid.cols; ++col)
        {
            const double cx = canvas.px((col + 0.5) * grid.resolution), cy = canvas.py((row + 0.5) * grid.resolution);
            int covering = 0;
            for (const Element &r : rects)
            {
                const double x = std::stod(r.attributes.at("x")), y = std::stod(r.attributes.at("y"));
                const double w = std::stod(r.attributes.at("width")), h = std::stod(r.attributes.at("height"));
                covering += cx > x && cx < x + w && cy > y && cy < y + h;
            }
            const bool occupied = grid.isOccupied(col, row);
            occupiedCells += occupied;
            EXPECT_EQ(covering, occupied ? 1 : 0) << "cell " << col << ", " << row;
        }
    EXPECT_LT(rects.size(), occupiedCells);

    OccupancyGridObstacle full;
    full.resolution = 0.1;
    full.cols = full.rows = 300;
    full.occupied.assign(90000, 1);
    viz::SvgCanvas fullCanvas(0.0, 0.0, 30.0, 30.0, 600.0);
    viz::drawStaticObstacle(fullCanvas, full, "", "fill='#000'");
    EXPECT_EQ(withNameAndFill(parseXml(fullCanvas.str()), "rect", "#000").size(), 1u);
}

TEST(RunSummary, SetNames)
{
    sim::SimulationConfig c;
    EXPECT_EQ(sim::robustnessSetName(c), "nominal");
    c.missProbability = 0.2;
    EXPECT_EQ(sim::robustnessSetName(c), "miss20");
    c.occlusion = true;
    EXPECT_EQ(sim::robustnessSetName(c), "miss20+occlusion");
    sim::SimulationConfig n;
    n.noiseScale = 3.0;
    EXPECT_EQ(sim::robustnessSetName(n), "noise3x");
}

TEST(RunSummary, CountsAndPercentilesOfRecords)
{
    std::vector<sim::RunRecord> records(4);
    for (std::size_t k = 0; k < records.size(); ++k)
    {
        sim::RunRecord &r = records[k];
        r.scenario = "cross";
        r.set = "nominal";
        r.seed = k + 1;
        r.planned = true;
        r.totalTime = 10.0 * static_cast<double>(k + 1);
        r.pathLength = 40.0 + static_cast<double>(k);
        r.minClearance = 1.0 - 0.1 * static_cast<double>(k);
        r.replans = static_cast<int>(k);
        for (int c = 1; c <= 100; ++c)
            r.cycleMs.push_back(c + 100.0 * static_cast<double>(k)); // run k: 100k+1 .. 100k+100
    }
    records[0].reached = records[1].reached = true;
    records[2].collided = true;
    records[3].stopped = records[3].frozen = true;
    records[0].timeToGoalRatio = 1.2;
    records[1].timeToGoalRatio = 1.6;
    records[2].timeToGoalRatio = records[3].timeToGoalRatio = NAN;
    const sim::RunSetSummary s = sim::summarizeRuns(records);
    EXPECT_EQ(s.collidedMoving, 0);
    EXPECT_EQ(s.collidedStanding, 1);
    EXPECT_EQ(s.frozen, 1);
    EXPECT_DOUBLE_EQ(s.timeRatioMedian, 1.4); // of the reached runs' 1.2 and 1.6
    records[2].collidedWhileMoving = true;
    EXPECT_EQ(sim::summarizeRuns(records).collidedMoving, 1);
    EXPECT_EQ(sim::summarizeRuns(records).collidedStanding, 0);
    EXPECT_EQ(s.runs, 4);
    EXPECT_EQ(s.reached, 2);
    EXPECT_EQ(s.collided, 1);
    EXPECT_EQ(s.stopped, 1);
    EXPECT_EQ(s.other, 0);
    EXPECT_DOUBLE_EQ(s.timeMedian, 15.0); // of the reached runs 10 and 20
    EXPECT_DOUBLE_EQ(s.lengthP90, 40.9);
    EXPECT_DOUBLE_EQ(s.minClearance, 0.7);
    EXPECT_EQ(s.cycles, 400);
    EXPECT_DOUBLE_EQ(s.cycleMax, 400.0);
    EXPECT_DOUBLE_EQ(s.cycleP99, 396.0); // 1..400: rank 396
    EXPECT_DOUBLE_EQ(s.cycleP50, 200.0);
    EXPECT_DOUBLE_EQ(s.worstRunCycleP99, 399.0);
    EXPECT_EQ(s.worstRunSeed, 4u);
    EXPECT_EQ(s.replansTotal, 6);
    EXPECT_EQ(s.replansMax, 3);
    EXPECT_TRUE(std::isnan(s.cpuShare)); // not measured
    // The JSON parses and says the same.
    const nlohmann::json j = nlohmann::json::parse(sim::summaryJson({s}, "\"jobs\": 2"));
    EXPECT_EQ(j["jobs"], 2);
    EXPECT_EQ(j["summaries"][0]["reached"], 2);
    EXPECT_TRUE(j["summaries"][0]["cpu_share"].is_null());
    EXPECT_DOUBLE_EQ(j["summaries"][0]["total_time_box"]["median"].get<double>(), 15.0);
    // Every table and CSV row has as many cells as its header.
    const auto cells = [](const std::string &line, char sep) { return std::count(line.begin(), line.end(), sep); };
    for (const auto &[text, sep] : {std::pair{sim::summaryMarkdown({s, s}), '|'},
                                    std::pair{sim::summaryCsv({s, s}), ','}, std::pair{sim::runsCsv(records), ','}})
    {
        std::istringstream lines(text);
        std::string header, line;
        std::getline(lines, header);
        int rows = 0;
        while (std::getline(lines, line))
            if (!line.empty())
            {
                EXPECT_EQ(cells(line, sep), cells(header, sep)) << line;
                ++rows;
            }
        EXPECT_GE(rows, 2);
    }
    const std::vector<Element> all = parseXml(sim::summarySvg({s}, "one set"));
    EXPECT_EQ(withClass(all, "box").size(), 2u); // time and length of cross
}

TEST(SimulateCli, TwoRunsWriteSummaryAndPictures)
{
    const test::TempDir dir;
    const std::string out = dir.file("runs");
    const VehicleParams vehicle = loadScenario(scenarioFile("pedestrian")).vehicle;
    const int status = cli::runSimulate({scenarioFile("pedestrian"), "--out", out, "--runs", "2", "--seed", "3"});
    ASSERT_NE(status, cli::EXIT_BAD_INPUT);
    const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
    ASSERT_EQ(summary["summaries"].size(), 1u);
    const nlohmann::json &s = summary["summaries"][0];
    EXPECT_EQ(s["runs"], 2);
    EXPECT_EQ(s["set"], "nominal");
    int reached = 0;
    std::vector<double> times;
    for (const char *run : {"/run_000", "/run_001"})
    {
        const std::string folder = out + run;
        const nlohmann::json m = nlohmann::json::parse(readFile(folder + "/metrics.json"));
        if (m["reached_goal"].get<bool>())
        {
            ++reached;
            times.push_back(m["total_time"].get<double>());
        }
        // profile.svg: one polyline each for speed and acceleration, one vertex per trace row, and
        // its highest speed vertex is the trace's max speed.
        const Trajectory trace = readTrajectoryCsv(folder + "/trace.csv");
        double vMax = 0.0;
        for (const TrajectorySample &r : trace)
            vMax = std::max(vMax, r.v);
        const std::vector<Element> profile = parseXml(readFile(folder + "/profile.svg"));
        const std::vector<Element> speed = withClass(profile, "speed");
        ASSERT_EQ(speed.size(), 1u);
        ASSERT_EQ(withClass(profile, "accel").size(), 1u);
        const std::vector<Eigen::Vector2d> pts = points(speed[0]);
        ASSERT_EQ(pts.size(), trace.size());
        const viz::ProfileLayout layout = viz::profileLayout(trace, viz::profileLimits(vehicle));
        double plotted = 0.0;
        for (const Eigen::Vector2d &p : pts)
            plotted = std::max(plotted, valueAtPixelY(layout, layout.panels.speed, p.y()));
        EXPECT_NEAR(plotted, vMax, 2e-3) << run;
        // speed.svg: the heat map's trace and its colour bar.
        const std::vector<Element> speedMap = parseXml(readFile(folder + "/speed.svg"));
        EXPECT_GE(withClass(speedMap, "speed-trace").size(), 1u);
        EXPECT_EQ(withClass(speedMap, "colourbar").size(), 24u);
        parseXml(readFile(folder + "/run.svg"));
    }
    EXPECT_EQ(s["reached"].get<int>(), reached);
    if (!times.empty())
    {
        EXPECT_DOUBLE_EQ(s["total_time_median"].get<double>(), viz::quantile(times, 0.5));
    }
    const std::vector<Element> box = parseXml(readFile(out + "/summary.svg"));
    EXPECT_EQ(withClass(box, "box").size(), reached > 0 ? 2u : 0u); // time and length, one scenario
    EXPECT_TRUE(std::filesystem::exists(out + "/summary.csv"));
    EXPECT_TRUE(std::filesystem::exists(out + "/runs.csv"));
}

TEST(SimulateCli, PngNeedsRsvgConvert)
{
    const test::TempDir dir;
    const char *oldPath = std::getenv("PATH");
    const std::string saved = oldPath ? oldPath : "";
    ::setenv("PATH", dir.path().c_str(), 1); // an empty folder: no rsvg-convert
    const std::string out = dir.file("png");
    EXPECT_EQ(cli::runSimulate({scenarioFile("pedestrian"), "--out", out, "--png"}), cli::EXIT_BAD_INPUT);
    ::setenv("PATH", saved.c_str(), 1);
    EXPECT_FALSE(std::filesystem::exists(out));
}

// rsvg-convert is a declared dependency (scripts/install-deps.sh installs librsvg2-bin): its absence
// fails this test rather than skipping it.
TEST(PngExport, ConvertsWithTheInstalledRsvgConvert)
{
    ASSERT_NE(viz::findRsvgConvert(), "") << viz::rsvgConvertMissingMessage();
    const test::TempDir dir;
    const std::string svg = dir.write("a.svg", viz::drawBoxPlotSvg({{"t", {{"x", {1, 2, 3}}}}}, 1, "png"));
    ASSERT_EQ(viz::convertSvgToPng(svg, dir.file("a.png")), "");
    const std::string png = readFile(dir.file("a.png"));
    ASSERT_GE(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.png.tmp")));
    EXPECT_NE(viz::convertSvgToPng(dir.file("missing.svg"), dir.file("b.png")), "");
    EXPECT_FALSE(std::filesystem::exists(dir.file("b.png")));
}

// A driven trace that backs up: forward 2 m along x at 1 m/s, then back 2 m at -1 m/s. run.svg draws the
// reversing pieces dashed orange (as `lastmile plan` draws a reversed stretch), speed.svg draws them dashed
// in the colour of |v|. Control: the same rows with v >= 0 draw no reversing piece.
TEST(RunPictures, ReversingPiecesAreDashed)
{
    Scenario scenario = loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/dynamic/pedestrian.json");
    scenario.vehicle.maxReverseSpeed = 1.5;
    sim::SimulationResult result;
    for (int k = 0; k <= 400; ++k)
    {
        TrajectorySample r;
        r.t = 0.01 * k;
        r.x = r.t <= 2.0 ? r.t : 4.0 - r.t;
        r.s = r.t;
        r.v = r.t < 2.0 ? 1.0 : (r.t > 2.0 ? -1.0 : 0.0);
        result.trace.push_back(r);
    }
    const auto reversing =
        [&](const sim::SimulationResult &res, std::size_t &forward, bool &dashedOrange, bool &speedDashed)
    {
        const std::vector<Element> run = parseXml(sim::runSvg(scenario, res));
        const std::vector<Element> back = withClass(run, "trace reverse");
        forward = withClass(run, "trace").size();
        dashedOrange = !back.empty();
        for (const Element &e : back)
            dashedOrange =
                dashedOrange && e.attributes.at("stroke") == "#d9480f" && e.attributes.count("stroke-dasharray");
        const std::vector<Element> speed = withClass(parseXml(sim::speedMapSvg(scenario, res)), "speed-trace reverse");
        speedDashed = !speed.empty();
        for (const Element &e : speed)
            speedDashed = speedDashed && e.attributes.count("stroke-dasharray");
        return back.size();
    };
    std::size_t forward = 0;
    bool orange = false, dashed = false;
    EXPECT_GT(reversing(result, forward, orange, dashed), 0u);
    EXPECT_GT(forward, 0u);
    EXPECT_TRUE(orange);
    EXPECT_TRUE(dashed);
    sim::SimulationResult ahead = result;
    for (TrajectorySample &r : ahead.trace)
        r.v = std::abs(r.v);
    EXPECT_EQ(reversing(ahead, forward, orange, dashed), 0u);
    EXPECT_FALSE(dashed);
}
