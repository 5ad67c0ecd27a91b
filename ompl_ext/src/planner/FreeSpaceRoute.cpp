#include "lastmile/ompl_ext/planner/FreeSpaceRoute.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/function_property_map.hpp>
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
        /** The most cells an end is joined to. */
        constexpr std::size_t JOIN_CELLS = (2 * END_JOIN_CELLS + 1) * (2 * END_JOIN_CELLS + 1);
        /** Steps per cell of the line test of the taut pulling. */
        constexpr int LINE_STEPS_PER_CELL = 4;
        /** Passes of the corners' sliding, and bisections of each slide (a corner ends within 1/64 of its way). */
        constexpr int TAUT_PASSES = 8;
        /** Spacing of the corners the sliding starts from, in cells: a wrapped obstacle gets a corner per
            this much of its outline, so the polygon can tighten to within a fraction of a cell of it. */
        constexpr double DENSE_SPACING_CELLS = 2.0;
        constexpr int SLIDE_BISECTIONS = 6;

        /** The 16-neighbourhood's half (the other half is the reverse): straight, diagonal and knight moves. */
        /** Grid::axes of a cell where the car fits at every heading: every axis known and valid. */
        constexpr std::uint16_t ALL_AXES = 0xffff;
        /** EdgeLength::axis of an edge from the start or into the goal: no heading test. */
        constexpr std::uint8_t NO_AXIS = 0xff;
        constexpr std::array<std::pair<int, int>, 8> NEIGHBOUR_OFFSETS{
            {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 1}, {1, 2}, {2, -1}, {1, -2}}};

        /** An edge: a move between cells, or a join of an end to a cell. */
        struct Move
        {
            std::uint8_t axis{NO_AXIS}; ///< the move's index in NEIGHBOUR_OFFSETS, either way
        };
        using RouteGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, Move,
                                                              boost::no_property, std::uint32_t, std::uint32_t>;
        using Vertex = boost::graph_traits<RouteGraph>::vertex_descriptor;
        using Edge = boost::graph_traits<RouteGraph>::edge_descriptor;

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
            std::size_t freeCount{0}; ///< cells marked free
            std::vector<char> free;   ///< the middle circle is free at the cell's centre
            std::vector<char> whole;  ///< ... and at every point of the cell (known so in a free block)
            /** Bit a: whether the car's footprint is valid at the cell's centre heading along
                NEIGHBOUR_OFFSETS[a] (either way: the footprint is symmetric) is known, bit 8 + a: it is; filled
                in as the search asks (holdsCarAlong()). */
            mutable std::vector<std::uint16_t> axes;
            std::array<Eigen::Vector2d, 2> ends; ///< start, goal
            const CollisionWorld *world{nullptr};
            double radius{0.0}; ///< the footprint's circle
            double inset{0.0};  ///< half the car's width: how far a centre must stay inside the bounds

            /** \e p lies \e margin farther inside the bounds than \e inset. */
            bool insetInside(const Eigen::Vector2d &p, double margin) const
            {
                const Bounds &b = world->bounds();
                const double d = inset + margin;
                return p.x() >= b.xmin + d && p.x() <= b.xmax - d && p.y() >= b.ymin + d && p.y() <= b.ymax - d;
            }
            /** How far inside the inset bounds the car fits at every heading: its rectangle's half-diagonal. */
            double openInset() const
            {
                const CircleFootprint &car = world->footprint();
                return 0.5 * std::hypot(car.length(), car.width()) - inset;
            }
            /** The exact test of a point: inside the inset bounds, and the middle circle there free. */
            bool pointFree(const Eigen::Vector2d &p) const
            {
                return insetInside(p, 0.0) && world->isCircleFree(Circle{p, radius});
            }
            /** The car's footprint is valid at vertex \e v heading along axis \e a (the ends: always). */
            bool holdsCarAlong(Vertex v, std::uint8_t a) const
            {
                if (v >= cellCount())
                    return true;
                if (axes[v] == 0) // nothing known yet: first the test of every heading at once
                {
                    const Eigen::Vector2d c = position(v);
                    if (insetInside(c, openInset()) &&
                        world->isCircleFree(Circle{c, world->footprint().boundingRadius()}))
                        axes[v] = ALL_AXES;
                }
                const auto known = static_cast<std::uint16_t>(1u << a),
                           valid = static_cast<std::uint16_t>(1u << (8 + a));
                if (!(axes[v] & known))
                {
                    const Eigen::Vector2d c = position(v);
                    const auto [di, dj] = NEIGHBOUR_OFFSETS[a];
                    const bool fits = world->isValid(Pose2{c.x(), c.y(), std::atan2(double(dj), double(di))});
                    axes[v] = static_cast<std::uint16_t>(axes[v] | known | (fits ? valid : 0u));
                }
                return (axes[v] & valid) != 0;
            }
            /** The cell test of a point: its cell is whole, or the exact test. */
            bool reachable(const Eigen::Vector2d &p) const
            {
                const auto [i, j] = cellOf(p);
                return (inside(i, j) && whole[index(i, j)]) || pointFree(p);
            }

            std::size_t cellCount() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
            Vertex index(int i, int j) const { return static_cast<Vertex>(j) * static_cast<Vertex>(nx) + i; }
            Vertex startVertex() const { return static_cast<Vertex>(cellCount()); }
            Vertex goalVertex() const { return static_cast<Vertex>(cellCount() + 1); }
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

        /** Marks cell (i, j) (see Grid); \e blockFree and \e blockOpen: its block holds the middle circle, the car at
            every heading, throughout. */
        void markCell(Grid &grid, int i, int j, bool blockFree, bool blockOpen)
        {
            const CollisionWorld &world = *grid.world;
            const Eigen::Vector2d c = grid.centre(i, j);
            const Vertex v = grid.index(i, j);
            grid.free[v] = grid.insetInside(c, 0.0) && (blockFree || world.isCircleFree(Circle{c, grid.radius}));
            if (!grid.free[v])
                return;
            const double cellReach = std::sqrt(0.5) * grid.side; // every point of the cell is this near its centre
            grid.whole[v] = blockFree && grid.insetInside(c, cellReach);
            grid.axes[v] = blockOpen && grid.insetInside(c, grid.openInset()) ? ALL_AXES : 0;
        }

        /** Marks the cells, a block's at once where its enlarged circles are free. */
        void markFreeCells(Grid &grid)
        {
            // Every point of a block lies within this of its centre.
            const double blockReach = std::sqrt(0.5) * BLOCK_CELLS * grid.side;
            const double bounding = grid.world->footprint().boundingRadius();
            grid.free.assign(grid.cellCount(), 0);
            grid.whole.assign(grid.cellCount(), 0);
            grid.axes.assign(grid.cellCount(), 0);
            for (int bj = 0; bj < grid.ny; bj += BLOCK_CELLS)
                for (int bi = 0; bi < grid.nx; bi += BLOCK_CELLS)
                {
                    const Eigen::Vector2d blockCentre =
                        grid.origin + grid.side * Eigen::Vector2d(bi + 0.5 * BLOCK_CELLS, bj + 0.5 * BLOCK_CELLS);
                    const bool blockFree = grid.world->isCircleFree(Circle{blockCentre, grid.radius + blockReach});
                    const bool blockOpen =
                        blockFree && grid.world->isCircleFree(Circle{blockCentre, bounding + blockReach});
                    for (int j = bj; j < std::min(bj + BLOCK_CELLS, grid.ny); ++j)
                        for (int i = bi; i < std::min(bi + BLOCK_CELLS, grid.nx); ++i)
                            markCell(grid, i, j, blockFree, blockOpen);
                }
        }

        /** The graph's edges and their lengths: 16-neighbour moves between free cells, the ends joined. */
        RouteGraph makeGraph(const Grid &grid)
        {
            // Edges sorted by source, as the graph stores them: every cell's moves (both ways of each axis), its
            // join into the goal, then the start's joins; the goal has no edges out.
            std::vector<std::pair<Vertex, Vertex>> edges;
            std::vector<Move> moves;
            const std::size_t capacity = 2 * NEIGHBOUR_OFFSETS.size() * grid.freeCount + 2 * JOIN_CELLS;
            edges.reserve(capacity);
            moves.reserve(capacity);
            const auto nearEnd = [&grid](int end, int i, int j)
            {
                const auto [ci, cj] = grid.cellOf(grid.ends[end]);
                return std::abs(i - ci) <= END_JOIN_CELLS && std::abs(j - cj) <= END_JOIN_CELLS;
            };
            for (int j = 0; j < grid.ny; ++j)
                for (int i = 0; i < grid.nx; ++i)
                {
                    if (!grid.isFree(i, j))
                        continue;
                    for (const int sign : {1, -1})
                        for (std::size_t a = 0; a < NEIGHBOUR_OFFSETS.size(); ++a)
                        {
                            const int di = sign * NEIGHBOUR_OFFSETS[a].first, dj = sign * NEIGHBOUR_OFFSETS[a].second;
                            if (!grid.moveFree(i, j, di, dj))
                                continue;
                            edges.emplace_back(grid.index(i, j), grid.index(i + di, j + dj));
                            moves.push_back({static_cast<std::uint8_t>(a)});
                        }
                    if (nearEnd(1, i, j))
                    {
                        edges.emplace_back(grid.index(i, j), grid.goalVertex());
                        moves.push_back({NO_AXIS});
                    }
                }
            const auto [ci, cj] = grid.cellOf(grid.ends[0]);
            for (int j = cj - END_JOIN_CELLS; j <= cj + END_JOIN_CELLS; ++j)
                for (int i = ci - END_JOIN_CELLS; i <= ci + END_JOIN_CELLS; ++i)
                    if (grid.isFree(i, j))
                    {
                        edges.emplace_back(grid.startVertex(), grid.index(i, j));
                        moves.push_back({NO_AXIS});
                    }
            return RouteGraph(boost::edges_are_sorted, edges.begin(), edges.end(), moves.begin(), grid.cellCount() + 2);
        }

        /** The vertices' positions from the start to the goal by A*; empty when the goal is not reached. */
        std::vector<Eigen::Vector2d> shortestCellRoute(const Grid &grid, const RouteGraph &graph)
        {
            const Vertex start = grid.startVertex(), goal = grid.goalVertex();
            std::vector<Vertex> predecessor(num_vertices(graph));
            std::vector<double> distance(num_vertices(graph));
            const Eigen::Vector2d goalPoint = grid.ends[1];
            const auto heuristic = [&grid, &goalPoint](Vertex v) { return (grid.position(v) - goalPoint).norm(); };
            // A move's length, or infinity (never relaxed) when the car does not fit along it at its ends: asked
            // only for the edges the search relaxes, so the footprint is tested only there.
            const auto length = boost::make_function_property_map<Edge, double>(
                [&grid, &graph](const Edge &e)
                {
                    const Vertex u = source(e, graph), v = target(e, graph);
                    const std::uint8_t axis = graph[e].axis;
                    const bool fits = axis == NO_AXIS || (grid.holdsCarAlong(u, axis) && grid.holdsCarAlong(v, axis));
                    return fits ? (grid.position(u) - grid.position(v)).norm()
                                : std::numeric_limits<double>::infinity();
                });
            try
            {
                boost::astar_search(graph, start, heuristic,
                                    boost::weight_map(length)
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
        grid.freeCount = static_cast<std::size_t>(std::count(grid.free.begin(), grid.free.end(), 1));
        freeCells_ = grid.freeCount;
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
