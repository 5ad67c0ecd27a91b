// `lastmile curves`: generate, load, export and draw the cubic-curvature curve library.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>

#include "CommandLine.h"
#include "Commands.h"
#include "SvgCanvas.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Footprint.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

namespace po = boost::program_options;

namespace lastmile::cli
{
    namespace
    {
        /** Blue (most negative) to red (most positive) through grey for curvature level i of n. */
        std::string levelColour(int i, int n)
        {
            const double t = n <= 1 ? 0.5 : static_cast<double>(i) / (n - 1);
            const int r = static_cast<int>(std::lround(40 + 200 * t));
            const int b = static_cast<int>(std::lround(240 - 200 * t));
            const int g = static_cast<int>(std::lround(90 + 60 * (1.0 - std::abs(2.0 * t - 1.0))));
            char buf[16];
            std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, b);
            return buf;
        }

        std::string fmt(const char *format, double v)
        {
            char buf[64];
            std::snprintf(buf, sizeof buf, format, v);
            return buf;
        }

        /** Draws the curves of start \e level, scaled by \e scale and shifted to \e origin. */
        void drawLevel(viz::SvgCanvas &svg, const CurveLibrary &lib, int level, const Eigen::Vector2d &origin,
                       double scale, double strokePx, double spacing)
        {
            for (const CurveEntry &e : lib.entries())
            {
                if (e.startLevel != level)
                    continue;
                std::vector<Eigen::Vector2d> pts;
                for (const PathNode &n : e.curve().sample(spacing))
                    pts.emplace_back(origin + scale * Eigen::Vector2d(n.pose.x, n.pose.y));
                svg.polyline(pts, "stroke='" + levelColour(e.endLevel, lib.curvatureLevelCount()) + "' stroke-width='" +
                                      fmt("%.2f", strokePx) + "' stroke-opacity='0.75'");
            }
        }

        void drawCar(viz::SvgCanvas &svg, const VehicleParams &v, const Eigen::Vector2d &origin, double scale)
        {
            const CircleFootprint fp(v.length, v.width);
            std::vector<Eigen::Vector2d> corners;
            for (const auto &c : fp.rectangleCorners(Pose2{}))
                corners.emplace_back(origin + scale * c);
            svg.polygon(corners, "fill='#e8e8e8' fill-opacity='0.6' stroke='#666' stroke-width='1'");
        }

        /** The paper's Fig. 5(b): every curve from the origin for kappa0 = 0, plus one panel per start level. */
        std::string drawLibrary(const CurveLibrary &lib)
        {
            const VehicleParams &v = lib.vehicle();
            const CurveLibraryConfig &c = lib.config();
            const int nk = lib.curvatureLevelCount(), zero = nk / 2;
            double ymax = v.width / 2, maxBeta = 0.0;
            for (const CurveEntry &e : lib.entries())
            {
                ymax = std::max(ymax, std::abs(e.dy));
                maxBeta = std::max(maxBeta, std::abs(e.beta));
            }
            ymax += 0.3;
            const double xmin = -v.length / 2 - 0.2, xmax = c.maxRadius + 0.4, w = xmax - xmin;
            const int cols = 3, rows = (nk + cols - 1) / cols;
            const double panelScale = 0.96 / cols, panelH = 2 * ymax * panelScale + 0.35;
            const double legendY = -ymax - 0.35;
            const double panelTop = legendY - 0.45;
            const double bottom = panelTop - rows * panelH - 0.1;
            viz::SvgCanvas svg(xmin, bottom, xmax, ymax + 0.8, 1000.0);

            svg.text({xmin + 0.1, ymax + 0.5},
                     "lastmile curve library: " + std::to_string(lib.size()) + " curves, car " + fmt("%.2g", v.length) +
                         " x " + fmt("%.2g", v.width) + " m, |kappa| <= " + fmt("%.3g", v.maxCurvature) +
                         ", |dkappa/ds| <= " + fmt("%.3g", v.maxCurvatureRate),
                     16.0, "fill='#222' font-weight='bold'");
            svg.text({xmin + 0.1, ymax + 0.2},
                     "top: all curves starting with kappa0 = 0 (colour: end curvature), dashed: the r rings " +
                         fmt("%.2f", c.minRadius) + " .. " + fmt("%.2f", c.maxRadius) +
                         " m; below: one panel per start curvature",
                     12.0);
            const auto ring = [&](const Eigen::Vector2d &o, double scale, double r)
            {
                std::vector<Eigen::Vector2d> pts;
                const double span = maxBeta + 0.15;
                for (int i = 0; i <= 40; ++i)
                {
                    const double a = -span + 2 * span * i / 40;
                    pts.emplace_back(o + scale * r * Eigen::Vector2d(std::cos(a), std::sin(a)));
                }
                svg.polyline(pts, "stroke='#999' stroke-dasharray='5 4' stroke-width='1'");
            };
            drawCar(svg, v, {0, 0}, 1.0);
            for (int i = 0; i < c.radiusCount; ++i)
                ring({0, 0}, 1.0, lib.radius(i));
            drawLevel(svg, lib, zero, {0, 0}, 1.0, 1.6, 0.1);

            const double step = w / nk;
            for (int k = 0; k < nk; ++k)
            {
                const double x0 = xmin + k * step + 0.05;
                svg.line({x0, legendY}, {x0 + 0.25 * step, legendY},
                         "stroke='" + levelColour(k, nk) + "' stroke-width='4'");
                svg.text({x0 + 0.3 * step, legendY - 0.05}, "kf " + fmt("%+.3f", lib.curvatureLevel(k)), 11.0);
            }
            for (int k = 0; k < nk; ++k)
            {
                const double px0 = xmin + (k % cols) * w / cols, top = panelTop - (k / cols) * panelH;
                const Eigen::Vector2d origin(px0 + (-xmin) * panelScale + 0.02, top - 0.3 - ymax * panelScale);
                svg.rect(px0 + 0.02, top - panelH + 0.02, px0 + w / cols - 0.02, top,
                         "fill='none' stroke='#ccc' stroke-width='1'");
                drawCar(svg, v, origin, panelScale);
                for (int i = 0; i < c.radiusCount; i += std::max(1, c.radiusCount - 1))
                    ring(origin, panelScale, lib.radius(i));
                drawLevel(svg, lib, k, origin, panelScale, 1.0, 0.2);
                svg.text({px0 + 0.08, top - 0.2}, "kappa0 = " + fmt("%+.3f", lib.curvatureLevel(k)) + " 1/m", 12.0);
            }
            return svg.str();
        }

        void printHelp(const po::options_description &desc)
        {
            std::printf("usage: lastmile curves [--vehicle scenario.json] [--table in.bin] [--out table.bin]\n"
                        "                       [--export table.csv] [--svg curves.svg] [--verbose]\n\n"
                        "Generate (or load) the cubic-curvature curve library for a vehicle, save it, export it as\n"
                        "CSV and draw it. With no output option it writes curves.svg.\n\n");
            std::ostringstream ss;
            ss << desc;
            std::printf("%s", ss.str().c_str());
        }
    } // namespace

    /** The command itself; runWritingOutputs() turns its OutputErrors into exit status 2. */
    static int curvesCommand(const std::vector<std::string> &args)
    {
        po::options_description desc("options");
        desc.add_options()("help,h",
                           "show this help")("vehicle", po::value<std::string>(),
                                             "take the vehicle from this scenario file (default: the built-in car)")(
            "table", po::value<std::string>(),
            "load this library file instead of generating (with --vehicle it must match that vehicle)")(
            "out", po::value<std::string>(), "write the library (binary) to this file")(
            "export", po::value<std::string>(), "write the library as CSV with a header row")(
            "svg", po::value<std::string>(), "draw the library (like the paper's Fig. 5(b))");
        bool verbose = false;
        addVerboseOption(desc, verbose);
        po::variables_map vm;
        if (const auto stop = parseCommandLine("curves", args, desc, po::positional_options_description(), vm,
                                               [&desc] { printHelp(desc); }))
            return *stop;

        // The built-in car: the shipped scenarios' vehicle (VehicleParams leaves the rate unbounded).
        VehicleParams vehicle;
        vehicle.maxCurvatureRate = 0.15;
        bool haveVehicle = false;
        if (vm.count("vehicle"))
        {
            try
            {
                vehicle = loadScenario(vm["vehicle"].as<std::string>()).vehicle;
                haveVehicle = true;
            }
            catch (const ScenarioError &e)
            {
                std::fprintf(stderr, "lastmile curves: %s\n", e.what());
                return EXIT_BAD_INPUT;
            }
        }

        // Every output is checked before the library is built; all replace the old files together at the end.
        OutputSet outputs;
        std::vector<std::pair<std::string, std::string>> named; // path, option
        for (const char *option : {"out", "export", "svg"})
            if (vm.count(option))
                named.emplace_back(vm[option].as<std::string>(), std::string("--") + option);
        if (named.empty())
            named.emplace_back("curves.svg", "--svg");
        for (const auto &[path, option] : named)
            outputs.add(path, option);

        const OmplMessages messages(verbose);
        try
        {
            const CurveLibrary lib = [&]
            {
                if (!vm.count("table"))
                    return CurveLibrary::generate(vehicle);
                const std::string table = vm["table"].as<std::string>();
                return haveVehicle ? loadCurveLibrary(table, vehicle, CurveLibraryConfig::defaultsFor(vehicle))
                                   : loadCurveLibrary(table);
            }();
            for (const auto &[path, option] : named)
                outputs.write(path, option == "--out"      ? serializeCurveLibrary(lib)
                                    : option == "--export" ? curveLibraryCsv(lib)
                                                           : drawLibrary(lib));
            std::printf("curve library: %zu curves, %d curvature levels, r in [%g, %g] m\n", lib.size(),
                        lib.curvatureLevelCount(), lib.config().minRadius, lib.config().maxRadius);
        }
        catch (const CurveLibraryError &e)
        {
            std::fprintf(stderr, "lastmile curves: %s\n", e.what());
            return EXIT_BAD_INPUT;
        }
        catch (const std::invalid_argument &e)
        {
            std::fprintf(stderr, "lastmile curves: bad vehicle or grid: %s\n", e.what());
            return EXIT_BAD_INPUT;
        }
        outputs.commit();
        for (const auto &named_output : named)
            std::printf("wrote %s\n", named_output.first.c_str());
        return EXIT_DONE;
    }

    int runCurves(const std::vector<std::string> &args)
    {
        return runWritingOutputs("curves", [&args] { return curvesCommand(args); });
    }
} // namespace lastmile::cli
