// Lattice feasibility search on the paper's disk worlds (resolution-limited): is there any forward,
// curvature-continuous path for this car, built from the planner's own table curves, between start and
// goal? (Some worlds are solved by no CurveBiRRT variant; are they feasible at all?)
//
// The search itself is latticeSearch() (LatticeSearch.h).
//
//   lattice_feasibility [--seeds 33,77,1-20] [--cell 0.25] [--headings 64] [--per-cell 1]
//                       [--time-limit 120] [--goal-link 12] [--weight 1] [--exact-goal 0]
//                       [--path-csv DIR]
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/planner/CurveLibraryCache.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

#include "LatticeSearch.h"

namespace
{
    using namespace lastmile;
    using bench::LatticeSearchOptions;
    using Result = bench::LatticeSearchResult;

    /** The command line: the search's settings, the worlds and where paths go. */
    struct Options : LatticeSearchOptions
    {
        std::vector<int> seeds;
        std::string pathDir;
    };

    void writePath(const std::string &file, const std::vector<CurveSegment> &segs)
    {
        std::ofstream out(file);
        out << "s,x,y,theta,kappa\n";
        for (const PathNode &n : sampleSegments(segs, 0.25))
            out << n.s << ',' << n.pose.x << ',' << n.pose.y << ',' << n.pose.theta << ',' << n.kappa << '\n';
    }

    std::vector<int> parseSeeds(const std::string &text)
    {
        std::vector<int> seeds;
        std::stringstream in(text);
        std::string item;
        while (std::getline(in, item, ','))
        {
            const std::size_t dash = item.find('-');
            if (dash == std::string::npos)
                seeds.push_back(std::stoi(item));
            else
                for (int k = std::stoi(item.substr(0, dash)); k <= std::stoi(item.substr(dash + 1)); ++k)
                    seeds.push_back(k);
        }
        return seeds;
    }

    int usage()
    {
        std::fprintf(stderr, "usage: lattice_feasibility [--seeds LIST] (e.g. 33,77,1-20; default: the 7 unsolved)\n"
                             "       [--cell M] [--headings N] [--per-cell K] [--time-limit S] [--goal-link M]\n"
                             "       [--weight W] [--exact-goal 0|1] [--path-csv DIR]\n");
        return 2;
    }
} // namespace

int main(int argc, char **argv)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    Options opt;
    opt.seeds = {33, 77, 102, 104, 114, 120, 137};
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h" || i + 1 >= argc)
            return usage();
        const std::string v = argv[++i];
        if (a == "--seeds")
            opt.seeds = parseSeeds(v);
        else if (a == "--cell")
            opt.cell = std::stod(v);
        else if (a == "--headings")
            opt.headings = std::stoi(v);
        else if (a == "--per-cell")
            opt.perCell = std::stoi(v);
        else if (a == "--time-limit")
            opt.timeLimit = std::stod(v);
        else if (a == "--goal-link")
            opt.goalLink = std::stod(v);
        else if (a == "--exact-goal")
        {
            opt.exactGoal = v == "1";
            if (v != "0" && v != "1")
                return usage();
        }
        else if (a == "--weight")
            opt.weight = std::stod(v);
        else if (a == "--path-csv")
            opt.pathDir = v;
        else
            return usage();
    }
    if (!(opt.cell > 0) || opt.headings < 1 || opt.perCell < 1 || opt.perCell > 255 || !(opt.weight >= 1.0))
        return usage();
    const auto library = sharedCurveLibrary(makeDiskWorld(1).vehicle);
    std::printf(
        "# cell %.3f m, %d headings, %d curvature levels, %d state(s) per cell, weight %.1f, %s goal, %.0f s limit;"
        " %zu table curves (%zu from curvature 0)\n",
        opt.cell, opt.headings, library->curvatureLevelCount(), opt.perCell, opt.weight,
        opt.exactGoal ? "exact" : "region", opt.timeLimit, library->size(),
        library->levelEntries(library->curvatureLevelCount() / 2).size());
    std::printf("%-5s %-9s %11s %10s %11s %8s %8s %-6s  %s\n", "seed", "status", "expansions", "nodes", "checks",
                "time_s", "length", "end", "validation");
    for (int seed : opt.seeds)
    {
        const Scenario sc = makeDiskWorld(static_cast<std::uint64_t>(seed));
        const Result r = bench::latticeSearch(sc, opt);
        const bool found = r.status == "found";
        std::printf("%-5d %-9s %11zu %10zu %11zu %8.2f %8.2f %-6s  %s\n", seed, r.status.c_str(), r.expansions, r.nodes,
                    r.collisionChecks, r.seconds, r.length, found ? r.end.c_str() : "-",
                    found ? r.validation.c_str() : "-");
        std::fflush(stdout);
        if (!opt.pathDir.empty() && !r.path.empty())
            writePath(opt.pathDir + "/lattice_seed" + std::to_string(seed) + ".csv", r.path);
    }
    return 0;
}
