#include "LatticeSearch.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/goals/GoalRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

#include "../../tests/support/PathChecks.h"

namespace lastmile::bench
{
    namespace
    {
        namespace ob = ompl::base;

        struct Node
        {
            PathNode node;
            CubicCurvatureCurve curve; ///< the edge from the parent (unused for the root)
            int parent{-1};
            double g{0.0};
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

    } // namespace

    LatticeSearchResult latticeSearch(const Scenario &sc, const LatticeSearchOptions &opt)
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

        LatticeSearchResult res;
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

} // namespace lastmile::bench
