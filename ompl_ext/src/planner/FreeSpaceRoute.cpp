#include "lastmile/ompl_ext/planner/FreeSpaceRoute.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"

namespace lastmile
{
    namespace
    {
        /** Cells per side of a block tested by one circle before its cells are tested one by one. */
        constexpr int BLOCK_CELLS = 4;
        /** Cells around the start's (goal's) own within which free cells are joined to it. */
        constexpr int END_JOIN_CELLS = 2;
        /** Steps per cell of the line test of the taut pulling. */
        constexpr int LINE_STEPS_PER_CELL = 4;
        /** Passes of the corners' sliding, and bisections of each slide (a corner ends within 1/64 of its way). */
        constexpr int TAUT_PASSES = 8;
        /** Spacing of the corners the sliding starts from, in cells: a wrapped obstacle gets a corner per
            this much of its outline, so the polygon can tighten to within a fraction of a cell of it. */
        constexpr double DENSE_SPACING_CELLS = 2.0;
        constexpr int SLIDE_BISECTIONS = 6;

        /** The 16-neighbourhood's half (the other half is the reverse): straight, diagonal and knight moves. */
        constexpr std::array<std::pair<int, int>, 8> NEIGHBOUR_OFFSETS{
            {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 1}, {1, 2}, {2, -1}, {1, -2}}};

        struct EdgeLength
        {
            double metres{0.0};
        };
        using RouteGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeLength>;
        using Vertex = boost::graph_traits<RouteGraph>::vertex_descriptor;

        /** Thrown by the visitor to end the search at the goal (Boost Graph's way to stop early). */
        struct GoalReached
        {
        };

        class StopAtGoal : public boost::default_astar_visitor
        {
        public:
            explicit StopAtGoal(Vertex goal) : goal_(goal) {}
            void examine_vertex(Vertex u, const RouteGraph &) const
            {
                if (u == goal_)
                    throw GoalReached{};
            }

        private:
            Vertex goal_;
        };

        /** The cells over the bounds and which are free; vertices are cells, then the start, then the goal. */
        struct Grid
        {
            Eigen::Vector2d origin;
            double side{0.0};
            int nx{0}, ny{0};
            std::vector<char> free;              ///< the middle circle is free at the cell's centre
            std::vector<char> whole;             ///< ... and at every point of the cell
            std::array<Eigen::Vector2d, 2> ends; ///< start, goal
            const CollisionWorld *world{nullptr};
            double radius{0.0}; ///< the footprint's circle
            double inset{0.0};  ///< half the car's width: how far a centre must stay inside the bounds

            /** The exact test of a point: inside the inset bounds, and the middle circle there free. */
            bool pointFree(const Eigen::Vector2d &p) const
            {
                const Bounds &b = world->bounds();
                return p.x() >= b.xmin + inset && p.x() <= b.xmax - inset && p.y() >= b.ymin + inset &&
                       p.y() <= b.ymax - inset && world->isCircleFree(Circle{p, radius});
            }
            /** The cell test of a point: its cell is whole, or the exact test. */
            bool reachable(const Eigen::Vector2d &p) const
            {
                const auto [i, j] = cellOf(p);
                return (inside(i, j) && whole[index(i, j)]) || pointFree(p);
            }

            std::size_t cellCount() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
            Vertex index(int i, int j) const { return static_cast<Vertex>(j) * static_cast<Vertex>(nx) + i; }
            Vertex startVertex() const { return cellCount(); }
            Vertex goalVertex() const { return cellCount() + 1; }
            bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny; }
            bool isFree(int i, int j) const { return inside(i, j) && free[index(i, j)]; }
            Eigen::Vector2d centre(int i, int j) const { return origin + side * Eigen::Vector2d(i + 0.5, j + 0.5); }
            std::pair<int, int> cellOf(const Eigen::Vector2d &p) const
            {
                const Eigen::Vector2d q = (p - origin) / side;
                return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
            }
            Eigen::Vector2d position(Vertex v) const
            {
                if (v >= cellCount())
                    return ends[v - cellCount()];
                return centre(static_cast<int>(v % static_cast<Vertex>(nx)),
                              static_cast<int>(v / static_cast<Vertex>(nx)));
            }
            /** A move of (di, dj) from (i, j) stays in free cells: its end and the cells it passes. */
            bool moveFree(int i, int j, int di, int dj) const
            {
                if (!isFree(i + di, j + dj))
                    return false;
                if (std::abs(di) + std::abs(dj) == 2) // diagonal: no corner cutting
                    return isFree(i + di, j) && isFree(i, j + dj);
                if (std::abs(di) + std::abs(dj) == 3) // knight: the two cells its line crosses
                {
                    const int si = std::abs(di) == 2 ? di / 2 : di, sj = std::abs(dj) == 2 ? dj / 2 : dj;
                    return isFree(i + si, j + sj) && (std::abs(di) == 2 ? isFree(i + si, j) : isFree(i, j + sj));
                }
                return true;
            }
        };

        /** Marks the free and whole cells: blocks whose enlarged circle is free at once, the others cell by cell. */
        void markFreeCells(Grid &grid)
        {
            const Bounds &b = grid.world->bounds();
            const auto insetInside = [&](const Eigen::Vector2d &c, double margin)
            {
                return c.x() >= b.xmin + grid.inset + margin && c.x() <= b.xmax - grid.inset - margin &&
                       c.y() >= b.ymin + grid.inset + margin && c.y() <= b.ymax - grid.inset - margin;
            };
            // Every point of a block (a cell) lies within this of its centre.
            const double blockReach = std::sqrt(0.5) * BLOCK_CELLS * grid.side;
            const double cellReach = std::sqrt(0.5) * grid.side;
            grid.free.assign(grid.cellCount(), 0);
            grid.whole.assign(grid.cellCount(), 0);
            for (int bj = 0; bj < grid.ny; bj += BLOCK_CELLS)
                for (int bi = 0; bi < grid.nx; bi += BLOCK_CELLS)
                {
                    const Eigen::Vector2d blockCentre =
                        grid.origin + grid.side * Eigen::Vector2d(bi + 0.5 * BLOCK_CELLS, bj + 0.5 * BLOCK_CELLS);
                    const bool blockFree = grid.world->isCircleFree(Circle{blockCentre, grid.radius + blockReach});
                    for (int j = bj; j < std::min(bj + BLOCK_CELLS, grid.ny); ++j)
                        for (int i = bi; i < std::min(bi + BLOCK_CELLS, grid.nx); ++i)
                        {
                            const Eigen::Vector2d c = grid.centre(i, j);
                            const Vertex v = grid.index(i, j);
                            grid.free[v] =
                                insetInside(c, 0.0) && (blockFree || grid.world->isCircleFree(Circle{c, grid.radius}));
                            grid.whole[v] = grid.free[v] && insetInside(c, cellReach) &&
                                            (blockFree || grid.world->isCircleFree(Circle{c, grid.radius + cellReach}));
                        }
                }
        }

        /** The graph's edges and their lengths: 16-neighbour moves between free cells, the ends joined. */
        RouteGraph makeGraph(const Grid &grid)
        {
            std::vector<std::pair<Vertex, Vertex>> edges;
            std::vector<EdgeLength> lengths;
            const auto add = [&](Vertex u, Vertex v)
            {
                const double metres = (grid.position(u) - grid.position(v)).norm();
                edges.emplace_back(u, v);
                lengths.push_back({metres});
                edges.emplace_back(v, u);
                lengths.push_back({metres});
            };
            for (int j = 0; j < grid.ny; ++j)
                for (int i = 0; i < grid.nx; ++i)
                {
                    if (!grid.isFree(i, j))
                        continue;
                    for (const auto &[di, dj] : NEIGHBOUR_OFFSETS)
                        if (grid.moveFree(i, j, di, dj))
                            add(grid.index(i, j), grid.index(i + di, j + dj));
                }
            for (int end = 0; end < 2; ++end)
            {
                const auto [ci, cj] = grid.cellOf(grid.ends[end]);
                for (int j = cj - END_JOIN_CELLS; j <= cj + END_JOIN_CELLS; ++j)
                    for (int i = ci - END_JOIN_CELLS; i <= ci + END_JOIN_CELLS; ++i)
                        if (grid.isFree(i, j))
                            add(end == 0 ? grid.startVertex() : grid.goalVertex(), grid.index(i, j));
            }
            return RouteGraph(boost::edges_are_unsorted_multi_pass, edges.begin(), edges.end(), lengths.begin(),
                              grid.cellCount() + 2);
        }

        /** The vertices' positions from the start to the goal by A*; empty when the goal is not reached. */
        std::vector<Eigen::Vector2d> shortestCellRoute(const Grid &grid, const RouteGraph &graph)
        {
            const Vertex start = grid.startVertex(), goal = grid.goalVertex();
            std::vector<Vertex> predecessor(num_vertices(graph));
            std::vector<double> distance(num_vertices(graph));
            const Eigen::Vector2d goalPoint = grid.ends[1];
            const auto heuristic = [&grid, &goalPoint](Vertex v) { return (grid.position(v) - goalPoint).norm(); };
            try
            {
                boost::astar_search(graph, start, heuristic,
                                    boost::weight_map(boost::get(&EdgeLength::metres, graph))
                                        .predecessor_map(boost::make_iterator_property_map(
                                            predecessor.begin(), boost::get(boost::vertex_index, graph)))
                                        .distance_map(boost::make_iterator_property_map(
                                            distance.begin(), boost::get(boost::vertex_index, graph)))
                                        .visitor(StopAtGoal(goal)));
                return {}; // the search ran out of vertices without examining the goal
            }
            catch (const GoalReached &)
            {
            }
            std::vector<Eigen::Vector2d> route;
            for (Vertex v = goal; v != start; v = predecessor[v])
                route.push_back(grid.position(v));
            route.push_back(grid.position(start));
            std::reverse(route.begin(), route.end());
            return route;
        }

        double polylineLength(const std::vector<Eigen::Vector2d> &points)
        {
            double length = 0.0;
            for (std::size_t k = 1; k < points.size(); ++k)
                length += (points[k] - points[k - 1]).norm();
            return length;
        }

        /** The line from \e a to \e b stays free (Grid::reachable(), LINE_STEPS_PER_CELL points per cell). */
        bool lineFree(const Grid &grid, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
        {
            const int steps =
                std::max(1, static_cast<int>(std::ceil(LINE_STEPS_PER_CELL * (b - a).norm() / grid.side)));
            for (int k = 1; k < steps; ++k)
                if (!grid.reachable(a + (b - a) * (static_cast<double>(k) / steps)))
                    return false;
            return true;
        }

        /** The cell route's corners pulled taut: a corner is dropped while the line past it stays free. */
        std::vector<Eigen::Vector2d> droppedCorners(const Grid &grid, const std::vector<Eigen::Vector2d> &route)
        {
            std::vector<Eigen::Vector2d> taut{route.front()};
            for (std::size_t k = 1; k + 1 < route.size(); ++k)
                if (!lineFree(grid, taut.back(), route[k + 1]))
                    taut.push_back(route[k]);
            taut.push_back(route.back());
            return taut;
        }

        /** \e route with points inserted so that none is farther than \e spacing from the next. */
        std::vector<Eigen::Vector2d> densified(const std::vector<Eigen::Vector2d> &route, double spacing)
        {
            std::vector<Eigen::Vector2d> dense{route.front()};
            for (std::size_t k = 1; k < route.size(); ++k)
            {
                const int pieces = std::max(1, static_cast<int>(std::ceil((route[k] - route[k - 1]).norm() / spacing)));
                for (int i = 1; i <= pieces; ++i)
                    dense.push_back(route[k - 1] + (route[k] - route[k - 1]) * (static_cast<double>(i) / pieces));
            }
            return dense;
        }

        /**
         * The corners slid towards the line between their neighbours as far as both lines stay free (bisection),
         * a corner that reaches it dropped, for TAUT_PASSES passes over corners DENSE_SPACING_CELLS apart: the polygon
         * tightens round the obstacles it wraps.
         */
        std::vector<Eigen::Vector2d> pulledTaut(const Grid &grid, std::vector<Eigen::Vector2d> route)
        {
            route = densified(route, DENSE_SPACING_CELLS * grid.side);
            for (int pass = 0; pass < TAUT_PASSES; ++pass)
                for (std::size_t k = 1; k + 1 < route.size();)
                {
                    const Eigen::Vector2d &a = route[k - 1], &b = route[k + 1];
                    if (lineFree(grid, a, b))
                    {
                        route.erase(route.begin() + static_cast<std::ptrdiff_t>(k));
                        continue;
                    }
                    const Eigen::Vector2d ab = b - a;
                    const double t = std::clamp((route[k] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
                    const Eigen::Vector2d from = route[k], towards = a + t * ab;
                    double free = 0.0, blocked = 1.0;
                    for (int step = 0; step < SLIDE_BISECTIONS; ++step)
                    {
                        const double mid = 0.5 * (free + blocked);
                        const Eigen::Vector2d q = from + mid * (towards - from);
                        (lineFree(grid, a, q) && lineFree(grid, q, b) ? free : blocked) = mid;
                    }
                    route[k] = from + free * (towards - from);
                    ++k;
                }
            return route;
        }
    } // namespace

    FreeSpaceRoute::FreeSpaceRoute(const CollisionWorld &world, const Eigen::Vector2d &start,
                                   const Eigen::Vector2d &goal, double resolution, std::size_t maxCells)
    {
        if (!std::isfinite(resolution) || !(resolution > 0.0))
            throw std::invalid_argument("FreeSpaceRoute: resolution must be a positive number of metres");
        if (maxCells == 0)
            throw std::invalid_argument("FreeSpaceRoute: maxCells must be positive");
        const Bounds &b = world.bounds();
        const double width = b.xmax - b.xmin, height = b.ymax - b.ymin;
        resolution_ = std::max(resolution, std::sqrt(width * height / static_cast<double>(maxCells)));
        Grid grid;
        grid.origin = Eigen::Vector2d(b.xmin, b.ymin);
        grid.side = resolution_;
        grid.nx = std::max(1, static_cast<int>(std::floor(width / resolution_)));
        grid.ny = std::max(1, static_cast<int>(std::floor(height / resolution_)));
        grid.ends = {start, goal};
        grid.world = &world;
        grid.radius = world.footprint().radius();
        grid.inset = 0.5 * world.footprint().width();
        markFreeCells(grid);
        freeCells_ = static_cast<std::size_t>(std::count(grid.free.begin(), grid.free.end(), 1));
        const std::vector<Eigen::Vector2d> cellRoute = shortestCellRoute(grid, makeGraph(grid));
        if (cellRoute.empty())
            return;
        points_ = droppedCorners(grid, pulledTaut(grid, droppedCorners(grid, cellRoute)));
        length_ = polylineLength(points_);
    }

    namespace
    {
        /** The farthest point up to \e lead m from \e pose along \e direction (+1 ahead, -1 behind) to which the
            car's footprint stays valid at the pose's heading. */
        Eigen::Vector2d leadPoint(const CollisionWorld &world, const Pose2 &pose, double lead, double direction)
        {
            const Eigen::Vector2d origin(pose.x, pose.y), axis(std::cos(pose.theta), std::sin(pose.theta));
            Eigen::Vector2d reached = origin;
            const int steps = static_cast<int>(std::floor(lead / FreeSpaceRoute::LEAD_STEP));
            for (int k = 1; k <= steps; ++k)
            {
                const Eigen::Vector2d p = origin + direction * k * FreeSpaceRoute::LEAD_STEP * axis;
                if (!world.isValid(Pose2{p.x(), p.y(), pose.theta}))
                    break;
                reached = p;
            }
            return reached;
        }

        double checkedLead(double lead)
        {
            if (!std::isfinite(lead) || lead < 0.0)
                throw std::invalid_argument("FreeSpaceRoute: the lead must be a non-negative number of metres");
            return lead;
        }
    } // namespace

    FreeSpaceRoute::FreeSpaceRoute(const CollisionWorld &world, const Pose2 &start, const Pose2 &goal, double lead,
                                   double resolution, std::size_t maxCells)
        : FreeSpaceRoute(world, leadPoint(world, start, checkedLead(lead), 1.0),
                         leadPoint(world, goal, checkedLead(lead), -1.0), resolution, maxCells)
    {
        if (!found())
            return;
        const Eigen::Vector2d startPoint(start.x, start.y), goalPoint(goal.x, goal.y);
        if (points_.front() != startPoint)
            points_.insert(points_.begin(), startPoint);
        if (points_.back() != goalPoint)
            points_.push_back(goalPoint);
        length_ = polylineLength(points_);
    }
} // namespace lastmile
