// Lattice feasibility search on the paper's disk worlds (resolution-limited): is there any forward,
// curvature-continuous path for this car, built from the planner's own table curves, between start and
// goal? (Some worlds are solved by no CurveBiRRT variant; are they feasible at all?)
//
// Search: A* (g = driven length, h = straight-line distance to the goal) over continuous states
// (x, y, theta, kappa) with duplicate detection on a lattice of cells (x, y on a square grid, theta in
// equal bins, kappa = the table's curvature levels, which every table curve ends on exactly). A cell
// holds at most --per-cell states (the first ones generated); a curve whose end falls in a full cell is
// not even collision checked. Motion primitives: every table entry of the node's curvature level (the
// planner's extend step: the table cell curves from CurveLibrary, driven from the node with
// curveEnd()), plus, from nodes near the goal, the boundary-value curve (CurveSolver via
// CurvatureStateSpace::connect) to the exact goal pose with curvature 0, split like the planner's long
// connections into pieces shorter than 0.75 car lengths. Validity exactly as the planner: the
// SpaceInformation's FootprintValidityChecker at the end state and CurveMotionValidator::checkCurve()
// along the curve (three circles vs the FCL CollisionWorld, proven spacing, 5 cm margin).
//
// Outcomes: found (the path is re-validated end to end: every edge with checkCurve() and isValid(),
// OMPL's PathGeometric::check() through the motion validator, distance 0 to the goal region, and an
// independent check: the exact car rectangle against every obstacle every 2 cm, limits, continuity,
// forward, ends; so a found path proves feasibility), exhausted (the open list ran empty: every cell
// reachable at this resolution was expanded; evidence, not proof, of infeasibility, since states are
// pruned by cell) or timeout.
//
//   lattice_feasibility [--seeds 33,77,1-20] [--cell 0.25] [--headings 64] [--per-cell 1]
//                       [--time-limit 120] [--goal-link 12] [--weight 1] [--exact-goal 0]
//                       [--path-csv DIR]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/goals/GoalRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/CurveLibraryCache.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

#include "../../tests/support/PathChecks.h"

namespace
{
    using namespace lastmile;
    namespace ob = ompl::base;

    struct Options
    {
        std::vector<int> seeds;
        double cell{0.25};
        int headings{64};
        int perCell{1};
        double timeLimit{120.0};
        double goalLink{12.0}; ///< goal connections are tried from nodes this close to the goal, m
        /** Only the connection to the exact goal pose with curvature 0 ends the search (the goal tree's root). */
        bool exactGoal{false};
        double weight{1.0}; ///< f = g + weight h: 1 is A*, larger finds paths sooner
        std::string pathDir;
    };

    struct Node
    {
        PathNode node;
        CubicCurvatureCurve curve; ///< the edge from the parent (unused for the root)
        int parent{-1};
        double g{0.0};
    };

    struct Result
    {
        std::string status; ///< found, exhausted, timeout
        std::size_t expansions{0};
        std::size_t nodes{0};
        std::size_t collisionChecks{0};
        double seconds{0.0};
        double length{0.0};
        std::string validation; ///< "ok" or the first failed check
        std::string end;        ///< "exact" (the goal pose, curvature 0) or "region" (inside the tolerances)
        std::vector<CurveSegment> path;
    };

    /** Re-validation of a found path with the planner's own machinery, then independently. */
    std::string validatePath(const Scenario &sc, const ob::SpaceInformationPtr &si, const CurveMotionValidator &mv,
                             const ob::GoalRegion &goal, const std::vector<CurveSegment> &segs)
    {
        ompl::geometric::PathGeometric path(si);
        ob::State *st = si->allocState();
        CurvatureStateSpace::fromNode(segs.front().start, st);
        path.append(st);
        for (std::size_t i = 0; i < segs.size(); ++i)
        {
            if (!mv.checkCurve(segs[i].start, segs[i].curve))
                return "checkCurve failed on edge " + std::to_string(i);
            CurvatureStateSpace::fromNode(segs[i].end(), st);
            if (!si->isValid(st))
                return "isValid failed at the end of edge " + std::to_string(i);
            path.append(st);
        }
        // distanceGoal() is 0 exactly on the region (what PoseGoalRegion::isSatisfied() also tests).
        const bool inGoal = goal.distanceGoal(st) == 0.0;
        si->freeState(st);
        if (!inGoal)
        {
            const PathNode e = segs.back().end();
            return "the goal region is not satisfied (ends at " + std::to_string(e.pose.x) + ", " +
                   std::to_string(e.pose.y) + ", " + std::to_string(e.pose.theta) + ")";
        }
        if (!path.check())
            return "PathGeometric::check() failed";
        const std::string why = test::firstPathViolation(sc, segs);
        return why.empty() ? "ok" : why;
    }

    Result search(const Scenario &sc, const Options &opt)
    {
        const auto t0 = std::chrono::steady_clock::now();
        const auto elapsed = [&]
        { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
        const auto ss = makeScenarioSetup(sc);
        ss->setup(); // loads the planner's curve library
        const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        const CurveLibrary &lib = *planner->curveLibrary();
        const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
        const auto *space = si->getStateSpace()->as<CurvatureStateSpace>();
        const auto mv = std::dynamic_pointer_cast<CurveMotionValidator>(si->getMotionValidator());
        const auto &goal = *ss->getProblemDefinition()->getGoal()->as<ob::GoalRegion>();

        const double xmin = sc.bounds.xmin, ymin = sc.bounds.ymin;
        const int nx = static_cast<int>(std::ceil((sc.bounds.xmax - xmin) / opt.cell));
        const int ny = static_cast<int>(std::ceil((sc.bounds.ymax - ymin) / opt.cell));
        const int nk = lib.curvatureLevelCount();
        const double binWidth = 2.0 * M_PI / opt.headings;
        std::vector<std::uint8_t> count(static_cast<std::size_t>(nx) * ny * opt.headings * nk, 0);
        const auto cellOf = [&](const Pose2 &p, int level) -> long
        {
            const int ix = static_cast<int>(std::floor((p.x - xmin) / opt.cell));
            const int iy = static_cast<int>(std::floor((p.y - ymin) / opt.cell));
            if (ix < 0 || iy < 0 || ix >= nx || iy >= ny)
                return -1;
            int it = static_cast<int>(std::floor((normalizeAngle(p.theta) + M_PI) / binWidth));
            it = (it % opt.headings + opt.headings) % opt.headings;
            return ((static_cast<long>(ix) * ny + iy) * opt.headings + it) * nk + level;
        };
        const Pose2 &gp = sc.goal.pose;
        const auto heuristic = [&](const Pose2 &p) { return std::hypot(gp.x - p.x, gp.y - p.y); };
        const auto inGoal = [&](const Pose2 &p)
        {
            return !opt.exactGoal && std::hypot(gp.x - p.x, gp.y - p.y) <= sc.goal.positionTolerance &&
                   std::abs(angleDifference(p.theta, gp.theta)) <= sc.goal.headingTolerance;
        };

        Result res;
        std::vector<Node> nodes;
        using Item = std::pair<double, int>; // f, node index
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
        Node root;
        root.node.pose = sc.start.pose;
        root.node.kappa = sc.start.kappa;
        const int startLevel = lib.exactCurvatureLevel(sc.start.kappa);
        if (startLevel < 0)
            throw std::runtime_error("the start curvature is not a table level");
        nodes.push_back(root);
        count[cellOf(root.node.pose, startLevel)] = 1;
        open.emplace(heuristic(root.node.pose), 0);
        ob::State *st = si->allocState();
        int goalNode = -1;
        std::vector<CurveSegment> goalLink; // pieces of the final connection, when the goal is reached by one
        PathNode goalPose;
        goalPose.pose = gp;
        const double maxPiece = MAX_EDGE_CAR_FRACTION * sc.vehicle.length; // as CurveBiRRT's links

        while (!open.empty() && goalNode < 0)
        {
            if ((res.expansions & 255U) == 0 && elapsed() > opt.timeLimit)
                break;
            const int ni = open.top().second;
            open.pop();
            ++res.expansions;
            const PathNode from = nodes[ni].node;
            const double g = nodes[ni].g;
            // Final connection to the exact goal (curvature 0), as the planner's direct link.
            if (heuristic(from.pose) <= opt.goalLink)
            {
                const CurveSolverResult r = space->connect(from, goalPose);
                if (r.converged() && r.curve.length() <= opt.goalLink * 1.5 && mv->withinLimits(r.curve))
                {
                    ++res.collisionChecks;
                    if (mv->checkCurve(from, r.curve))
                    {
                        goalLink = splitCurve(from, r.curve, maxPiece);
                        goalNode = ni;
                        break;
                    }
                }
            }
            const int level = lib.exactCurvatureLevel(from.kappa);
            const CurveEntryRange range = lib.levelEntries(level);
            const double c = std::cos(from.pose.theta), s = std::sin(from.pose.theta);
            for (std::size_t i = range.begin; i < range.end; ++i)
            {
                const CurveEntry &e = lib.entry(i);
                // Cheap end pose from the entry's own (dx, dy, dtheta) to skip full cells unchecked.
                const Pose2 guess{from.pose.x + c * e.dx - s * e.dy, from.pose.y + s * e.dx + c * e.dy,
                                  from.pose.theta + e.dtheta};
                const long cell = cellOf(guess, e.endLevel);
                if (cell < 0 || count[cell] >= opt.perCell)
                    continue;
                const CubicCurvatureCurve curve = e.curve();
                PathNode end = curveEnd(from, curve);
                end.kappa = lib.curvatureLevel(e.endLevel);
                const long endCell = cellOf(end.pose, e.endLevel);
                if (endCell < 0 || count[endCell] >= opt.perCell)
                    continue;
                CurvatureStateSpace::fromNode(end, st);
                ++res.collisionChecks;
                if (!si->isValid(st) || !mv->checkCurve(from, curve))
                    continue;
                ++count[endCell];
                Node child;
                child.node = end;
                child.curve = curve;
                child.parent = ni;
                child.g = g + curve.length();
                nodes.push_back(child);
                const int ci = static_cast<int>(nodes.size() - 1);
                if (inGoal(end.pose))
                {
                    goalNode = ci;
                    break;
                }
                open.emplace(child.g + opt.weight * heuristic(end.pose), ci);
            }
        }
        si->freeState(st);
        res.nodes = nodes.size();
        res.seconds = elapsed();
        if (goalNode < 0)
        {
            res.status = open.empty() ? "exhausted" : "timeout";
            return res;
        }
        res.status = "found";
        res.end = goalLink.empty() ? "region" : "exact";
        std::vector<CurveSegment> chain;
        for (int k = goalNode; nodes[k].parent >= 0; k = nodes[k].parent)
            chain.push_back(CurveSegment{nodes[nodes[k].parent].node, nodes[k].curve});
        res.path.assign(chain.rbegin(), chain.rend());
        res.path.insert(res.path.end(), goalLink.begin(), goalLink.end());
        res.length = totalLength(res.path);
        res.validation = validatePath(sc, si, *mv, goal, res.path);
        return res;
    }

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
        const Result r = search(sc, opt);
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
