#include "TrajectoryJudge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <variant>

#include <Eigen/Core>

namespace lastmile::test
{
    namespace
    {
        using Point = Eigen::Vector2d;
        using Quad = std::array<Point, 4>;
        const double INF = std::numeric_limits<double>::infinity();

        // ---- Exact planar geometry of the judge's own (closed sets: touching counts as meeting). ----

        double cross(const Point &a, const Point &b)
        {
            return a.x() * b.y() - a.y() * b.x();
        }

        double wrapAngle(double a)
        {
            return std::remainder(a, 2.0 * M_PI);
        }

        Quad rectangle(const Point &centre, double heading, double length, double width)
        {
            const Point u(std::cos(heading), std::sin(heading)), n(-u.y(), u.x());
            const Point a = 0.5 * length * u, b = 0.5 * width * n;
            return {centre - a - b, centre + a - b, centre + a + b, centre - a + b};
        }

        Quad box(double xmin, double ymin, double xmax, double ymax)
        {
            return {Point(xmin, ymin), Point(xmax, ymin), Point(xmax, ymax), Point(xmin, ymax)};
        }

        double pointSegmentDistance(const Point &p, const Point &a, const Point &b)
        {
            const Point ab = b - a;
            const double len2 = ab.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
            return (a + t * ab - p).norm();
        }

        /** Closed segments [a0, a1] and [b0, b1] share a point (sign tests; collinear overlaps by distance). */
        bool segmentsMeet(const Point &a0, const Point &a1, const Point &b0, const Point &b1)
        {
            const double d1 = cross(a1 - a0, b0 - a0), d2 = cross(a1 - a0, b1 - a0);
            const double d3 = cross(b1 - b0, a0 - b0), d4 = cross(b1 - b0, a1 - b0);
            if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
                ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)))
                return true;
            return pointSegmentDistance(b0, a0, a1) == 0.0 || pointSegmentDistance(b1, a0, a1) == 0.0 ||
                   pointSegmentDistance(a0, b0, b1) == 0.0 || pointSegmentDistance(a1, b0, b1) == 0.0;
        }

        double segmentSegmentDistance(const Point &a0, const Point &a1, const Point &b0, const Point &b1)
        {
            if (segmentsMeet(a0, a1, b0, b1))
                return 0.0;
            return std::min({pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                             pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
        }

        /** Even-odd crossing rule (points on the boundary are decided by the distances instead). */
        bool pointInside(const Point &p, const Point *poly, std::size_t n)
        {
            bool inside = false;
            for (std::size_t i = 0, j = n - 1; i < n; j = i++)
                if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
                    p.x() <
                        (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) + poly[i].x())
                    inside = !inside;
            return inside;
        }

        /** Distance from \e p to the filled polygon: 0 inside or on it. */
        double pointRegionDistance(const Point &p, const Point *poly, std::size_t n)
        {
            if (pointInside(p, poly, n))
                return 0.0;
            double d = INF;
            for (std::size_t i = 0; i < n; ++i)
                d = std::min(d, pointSegmentDistance(p, poly[i], poly[(i + 1) % n]));
            return d;
        }

        /** Distance between two filled simple polygons: 0 when they share a point. */
        double regionDistance(const Point *a, std::size_t na, const Point *b, std::size_t nb)
        {
            double d = INF;
            for (std::size_t i = 0; i < na; ++i)
                for (std::size_t j = 0; j < nb; ++j)
                {
                    d = std::min(d, segmentSegmentDistance(a[i], a[(i + 1) % na], b[j], b[(j + 1) % nb]));
                    if (d == 0.0)
                        return 0.0;
                }
            if (pointInside(a[0], b, nb) || pointInside(b[0], a, na))
                return 0.0;
            return d;
        }

        double quadDistance(const Quad &a, const Quad &b)
        {
            return regionDistance(a.data(), 4, b.data(), 4);
        }

        double quadDiskDistance(const Quad &q, const Point &centre, double radius)
        {
            return std::max(0.0, pointRegionDistance(centre, q.data(), 4) - radius);
        }

        // ---- The judged motion. ----

        /** The ego pose between rows: linear in time, heading the short way. */
        struct EgoPose
        {
            Point centre;
            double heading;
        };

        EgoPose egoAt(const TrajectorySample &a, const TrajectorySample &b, double t)
        {
            const double f = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
            return {Point(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)), a.theta + f * wrapAngle(b.theta - a.theta)};
        }

        /** A scripted obstacle's pose at \e t: its waypoints joined linearly, standing before and after. */
        EgoPose obstacleAt(const std::vector<Waypoint> &w, double t)
        {
            if (t <= w.front().t)
                return {Point(w.front().pose.x, w.front().pose.y), w.front().pose.theta};
            if (t >= w.back().t)
                return {Point(w.back().pose.x, w.back().pose.y), w.back().pose.theta};
            std::size_t k = 0;
            while (w[k + 1].t < t)
                ++k;
            const Waypoint &a = w[k], &b = w[k + 1];
            const double f = (t - a.t) / (b.t - a.t);
            return {Point(a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y)),
                    a.pose.theta + f * wrapAngle(b.pose.theta - a.pose.theta)};
        }

        /** Farthest any point within \e reach of a scripted obstacle's centre moves during [ta, tb]. */
        double obstacleTravel(const std::vector<Waypoint> &w, double reach, double ta, double tb)
        {
            double d = 0.0;
            for (std::size_t k = 0; k + 1 < w.size(); ++k)
            {
                const double lo = std::max(ta, w[k].t), hi = std::min(tb, w[k + 1].t);
                if (hi <= lo)
                    continue;
                const Waypoint &a = w[k], &b = w[k + 1];
                const double step = std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y) +
                                    reach * std::abs(wrapAngle(b.pose.theta - a.pose.theta));
                d += step * (hi - lo) / (b.t - a.t);
            }
            return d;
        }

        /**
         * One thing the footprint must keep clear of: its clearance to the footprint at a time (negative:
         * violated; for an obstacle 0 is violated too, touching counts) and how far its own points move.
         */
        struct Item
        {
            std::string name;
            std::function<double(const Quad &footprint, double t)> clearance;
            std::function<double(double ta, double tb)> travel;
            bool touchingAllowed{false}; ///< the bounds: a corner on the edge is still inside
        };

        bool violated(const Item &item, double clearance)
        {
            return item.touchingAllowed ? clearance < 0.0 : clearance <= 0.0;
        }

        /**
         * The occupied cells of a grid that border a free cell (or the grid's edge), bucketed by 1 m: the
         * distance to the occupied region is the distance to these cells, unless the footprint's centre lies
         * in an occupied cell.
         */
        class GridCells
        {
        public:
            static constexpr double BUCKET = 1.0;

            explicit GridCells(const OccupancyGridObstacle &g) : grid_(g)
            {
                for (int row = 0; row < g.rows; ++row)
                    for (int col = 0; col < g.cols; ++col)
                        if (g.isOccupied(col, row) && !(g.isOccupied(col - 1, row) && g.isOccupied(col + 1, row) &&
                                                        g.isOccupied(col, row - 1) && g.isOccupied(col, row + 1)))
                        {
                            const Point lo = cellLow(col, row);
                            buckets_[key(lo + Point::Constant(0.5 * g.resolution))].push_back(lo);
                        }
            }

            /** min(cap, distance from \e q to the occupied cells): cells farther than cap are not looked at. */
            double distance(const Quad &q, double cap) const
            {
                Point lo = q[0], hi = q[0];
                for (const Point &p : q)
                {
                    lo = lo.cwiseMin(p);
                    hi = hi.cwiseMax(p);
                }
                const Point centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
                const int col = static_cast<int>(std::floor((centre.x() - grid_.origin.x()) / grid_.resolution));
                const int row = static_cast<int>(std::floor((centre.y() - grid_.origin.y()) / grid_.resolution));
                if (grid_.isOccupied(col, row))
                    return 0.0;
                double d = cap;
                const double r = grid_.resolution, halfDiagonal = std::sqrt(0.5) * r;
                // A cell within cap of q has its centre within cap + r / 2 of q's bounding box.
                const auto [k0x, k0y] = key(lo - Point::Constant(cap + r));
                const auto [k1x, k1y] = key(hi + Point::Constant(cap + r));
                for (long kx = k0x; kx <= k1x; ++kx)
                    for (long ky = k0y; ky <= k1y; ++ky)
                    {
                        const auto it = buckets_.find({kx, ky});
                        if (it == buckets_.end())
                            continue;
                        for (const Point &cell : it->second)
                        {
                            const Point mid = cell + Point::Constant(0.5 * r);
                            if (pointRegionDistance(mid, q.data(), 4) - halfDiagonal >= d)
                                continue;
                            d = std::min(d, quadDistance(q, box(cell.x(), cell.y(), cell.x() + r, cell.y() + r)));
                            if (d == 0.0)
                                return 0.0;
                        }
                    }
                return d;
            }

        private:
            Point cellLow(int col, int row) const { return grid_.origin + grid_.resolution * Point(col, row); }
            static std::pair<long, long> key(const Point &p)
            {
                return {static_cast<long>(std::floor(p.x() / BUCKET)), static_cast<long>(std::floor(p.y() / BUCKET))};
            }

            const OccupancyGridObstacle &grid_;
            std::map<std::pair<long, long>, std::vector<Point>> buckets_;
        };

        /** Grid distances are searched this far only (a capped distance is as good a clearance for the proof). */
        constexpr double GRID_SEARCH_CAP = 0.5;

        double halfDiagonal(const ObstacleShape &s)
        {
            return s.type == ObstacleShape::Type::Disk ? 0.0 : 0.5 * std::hypot(s.length, s.width);
        }

        std::vector<Item> itemsOf(const Scenario &sc, std::vector<std::unique_ptr<GridCells>> &grids)
        {
            std::vector<Item> items;
            const auto still = [](double, double) { return 0.0; };
            const Bounds b = sc.bounds;
            items.push_back({"the bounds",
                             [b](const Quad &q, double)
                             {
                                 double d = INF;
                                 for (const Point &p : q)
                                     d = std::min({d, p.x() - b.xmin, b.xmax - p.x(), p.y() - b.ymin, b.ymax - p.y()});
                                 return d;
                             },
                             still, true});
            for (std::size_t i = 0; i < sc.staticObstacles.size(); ++i)
            {
                const std::string name = "static obstacle " + std::to_string(i);
                const StaticObstacle &o = sc.staticObstacles[i];
                if (const auto *disk = std::get_if<DiskObstacle>(&o))
                    items.push_back({name,
                                     [disk](const Quad &q, double)
                                     { return quadDiskDistance(q, disk->centre, disk->radius); },
                                     still});
                else if (const auto *points = std::get_if<PointsObstacle>(&o))
                    items.push_back({name,
                                     [points](const Quad &q, double)
                                     {
                                         double d = INF;
                                         for (const Point &p : points->points)
                                             d = std::min(d, quadDiskDistance(q, p, points->radius));
                                         return d;
                                     },
                                     still});
                else if (const auto *polygon = std::get_if<PolygonObstacle>(&o))
                    items.push_back(
                        {name,
                         [polygon](const Quad &q, double)
                         { return regionDistance(q.data(), 4, polygon->vertices.data(), polygon->vertices.size()); },
                         still});
                else
                {
                    grids.push_back(std::make_unique<GridCells>(std::get<OccupancyGridObstacle>(o)));
                    const GridCells *cells = grids.back().get();
                    items.push_back(
                        {name, [cells](const Quad &q, double) { return cells->distance(q, GRID_SEARCH_CAP); }, still});
                }
            }
            for (const MovingObstacle &o : sc.movingObstacles)
            {
                const std::vector<Waypoint> &w = o.trajectory.waypoints();
                const ObstacleShape shape = o.shape;
                items.push_back({"moving obstacle '" + o.id + "'",
                                 [&w, shape](const Quad &q, double t)
                                 {
                                     const EgoPose p = obstacleAt(w, t);
                                     if (shape.type == ObstacleShape::Type::Disk)
                                         return quadDiskDistance(q, p.centre, shape.radius);
                                     return quadDistance(q, rectangle(p.centre, p.heading, shape.length, shape.width));
                                 },
                                 [&w, reach = halfDiagonal(shape)](double ta, double tb)
                                 { return obstacleTravel(w, reach, ta, tb); }});
            }
            return items;
        }

        std::string at(const TrajectorySample &r)
        {
            std::ostringstream s;
            s.precision(10);
            s << " at t = " << r.t << " (row x = " << r.x << ", y = " << r.y << ")";
            return s.str();
        }

        /**
         * Proves the motion between rows \e a and \e b clear of \e item: an interval is free when its end
         * clearances add up to more than the farthest the footprint and the item move in it (each clearance
         * is 1-Lipschitz in that motion), else it is halved. Returns the violation, or "".
         */
        std::string proveInterval(const Item &item, const TrajectorySample &a, const TrajectorySample &b,
                                  double egoReach, double resolution, const VehicleParams &v)
        {
            const auto footprintAt = [&](double t)
            {
                const EgoPose p = egoAt(a, b, t);
                return rectangle(p.centre, p.heading, v.length, v.width);
            };
            const double egoStep = std::hypot(b.x - a.x, b.y - a.y) + egoReach * std::abs(wrapAngle(b.theta - a.theta));
            const auto travel = [&](double ta, double tb)
            { return egoStep * (tb - ta) / (b.t - a.t) + item.travel(ta, tb); };
            struct Span
            {
                double ta, ca, tb, cb;
            };
            std::vector<Span> stack{
                {a.t, item.clearance(footprintAt(a.t), a.t), b.t, item.clearance(footprintAt(b.t), b.t)}};
            while (!stack.empty())
            {
                const Span s = stack.back();
                stack.pop_back();
                if (violated(item, s.ca) || violated(item, s.cb))
                {
                    std::ostringstream why;
                    why.precision(10);
                    why << "the footprint meets " << item.name << " at t = " << (violated(item, s.ca) ? s.ta : s.tb)
                        << " (clearance " << std::min(s.ca, s.cb) << " m)";
                    return why.str();
                }
                const double move = travel(s.ta, s.tb);
                if (0.5 * (s.ca + s.cb - move) > 0.0 || move < resolution)
                    continue;
                const double tm = 0.5 * (s.ta + s.tb);
                const double cm = item.clearance(footprintAt(tm), tm);
                stack.push_back({tm, cm, s.tb, s.cb});
                stack.push_back({s.ta, s.ca, tm, cm});
            }
            return "";
        }

        bool finiteRow(const TrajectorySample &r)
        {
            for (const double x : {r.t, r.x, r.y, r.theta, r.kappa, r.s, r.v, r.a})
                if (!std::isfinite(x))
                    return false;
            return true;
        }

        /** The row's own limits: speed, acceleration, curvature. */
        std::string rowLimitViolation(const TrajectorySample &r, const VehicleParams &v, double tol)
        {
            if (!finiteRow(r))
                return "a non-finite value" + at(r);
            if (r.v < 0.0 && v.maxReverseSpeed <= 0.0)
                return "negative speed" + at(r);
            if (r.v < -v.maxReverseSpeed * (1.0 + tol))
                return "speed " + std::to_string(r.v) + " below -max_reverse_speed" + at(r);
            if (r.v > v.maxSpeed * (1.0 + tol))
                return "speed " + std::to_string(r.v) + " above max_speed" + at(r);
            if (std::abs(r.a) > v.maxAccel * (1.0 + tol))
                return "|a| " + std::to_string(r.a) + " above max_accel" + at(r);
            if (std::abs(r.kappa) > v.maxCurvature * (1.0 + tol))
                return "|kappa| " + std::to_string(r.kappa) + " above max_curvature" + at(r);
            return "";
        }

        /** Between two rows: the format's spacing, the limits on the change, and continuity. */
        std::string stepViolation(const TrajectorySample &p, const TrajectorySample &q, const VehicleParams &v,
                                  const JudgeOptions &o)
        {
            const double dt = q.t - p.t, ds = q.s - p.s, tol = o.limitTolerance;
            if (!(dt > 0.0))
                return "time not increasing" + at(q);
            if (dt > o.maxRowTimeStep + 1e-9)
                return "rows more than " + std::to_string(o.maxRowTimeStep) + " s apart" + at(q);
            if (ds < 0.0)
                return "s decreasing" + at(q);
            if (ds > o.maxRowDistanceStep + 1e-9)
                return "rows more than " + std::to_string(o.maxRowDistanceStep) + " m apart" + at(q);
            // A direction changes only at a row at rest (a cusp); the step's direction is its rows' sign.
            if (p.v * q.v < 0.0)
                return "direction changes without stopping" + at(q);
            const double direction = p.v < 0.0 || q.v < 0.0 ? -1.0 : 1.0;
            const double topSpeed = direction > 0.0 ? v.maxSpeed : v.maxReverseSpeed;
            if (ds > topSpeed * dt * (1.0 + tol))
                return "mean speed between rows above the direction's limit" + at(q);
            if (std::abs(q.v - p.v) > v.maxAccel * dt * (1.0 + tol))
                return "speed change between rows above max_accel" + at(q);
            // Speed piecewise linear with at most one kink between rows: s within amax dt^2 / 4 of the trapezoid.
            if (std::abs(ds - 0.5 * direction * (p.v + q.v) * dt) > 0.25 * v.maxAccel * dt * dt * (1.0 + tol) + 1e-9)
                return "s does not advance with the speeds" + at(q);
            if (std::isfinite(v.maxCurvatureRate) &&
                std::abs(q.kappa - p.kappa) > v.maxCurvatureRate * ds * (1.0 + tol) + 1e-12)
                return "curvature rate above max_curvature_rate" + at(q);
            const double dtheta = wrapAngle(q.theta - p.theta), c = o.roundingTolerance;
            if (std::abs(dtheta) > v.maxCurvature * ds * (1.0 + tol) + c)
                return "heading turns faster than max_curvature allows" + at(q);
            if (!o.checkContinuity)
                return "";
            // Bounds that hold for every curve of arc length ds between the rows with |kappa| <= kmax and
            // |dkappa/ds| <= R (see the header); with R unbounded only the curvature bounds apply.
            const double kmax = v.maxCurvature, rate = v.maxCurvatureRate;
            const Point chord(q.x - p.x, q.y - p.y);
            if (chord.norm() > ds + c || chord.norm() < ds - 0.5 * ds * std::pow(kmax * ds, 2) - c)
                return "position jump: moved " + std::to_string(chord.norm()) + " m for ds = " + std::to_string(ds) +
                       at(q);
            const double mid = p.theta + 0.5 * dtheta;
            const double sideways =
                std::min(1.5 * kmax * ds * ds, std::isfinite(rate) ? 1.01 * rate * std::pow(ds, 3) / 12.0 : INF);
            if (std::abs(cross(Point(std::cos(mid), std::sin(mid)), chord)) > sideways + c)
                return "moved sideways to the heading" + at(q);
            if (std::isfinite(rate) &&
                std::abs(dtheta - direction * 0.5 * (p.kappa + q.kappa) * ds) > 0.25 * rate * ds * ds + c)
                return "heading change does not match the curvature" + at(q);
            return "";
        }

        std::string startViolation(const Scenario &sc, const TrajectorySample &r, const JudgeOptions &o)
        {
            if (r.t != o.startTime)
                return "does not start at t = " + std::to_string(o.startTime) + at(r);
            if (std::hypot(r.x - sc.start.pose.x, r.y - sc.start.pose.y) > 1e-9 ||
                std::abs(wrapAngle(r.theta - sc.start.pose.theta)) > 1e-9)
                return "does not start at the start pose" + at(r);
            if (std::abs(r.kappa - sc.start.kappa) > 1e-9 || std::abs(r.v - std::max(0.0, sc.start.v)) > 1e-9)
                return "does not start with the start curvature and speed" + at(r);
            return "";
        }

        std::string goalViolation(const Scenario &sc, const TrajectorySample &r)
        {
            if (std::hypot(r.x - sc.goal.pose.x, r.y - sc.goal.pose.y) > sc.goal.positionTolerance)
                return "ends outside the goal's position tolerance" + at(r);
            if (std::abs(wrapAngle(r.theta - sc.goal.pose.theta)) > sc.goal.headingTolerance)
                return "ends outside the goal's heading tolerance" + at(r);
            if (r.v != 0.0)
                return "does not end at rest" + at(r);
            return "";
        }
    } // namespace

    std::string firstTrajectoryViolation(const Scenario &scenario, const Trajectory &trajectory,
                                         const JudgeOptions &options)
    {
        if (trajectory.size() < 2)
            return "fewer than two rows";
        const VehicleParams &v = scenario.vehicle;
        if (options.checkStart)
            if (std::string why = startViolation(scenario, trajectory.front(), options); !why.empty())
                return why;
        for (std::size_t i = 0; i < trajectory.size(); ++i)
        {
            if (std::string why = rowLimitViolation(trajectory[i], v, options.limitTolerance); !why.empty())
                return why;
            if (i > 0)
                if (std::string why = stepViolation(trajectory[i - 1], trajectory[i], v, options); !why.empty())
                    return why;
        }
        if (options.checkGoal)
            if (std::string why = goalViolation(scenario, trajectory.back()); !why.empty())
                return why;
        std::vector<std::unique_ptr<GridCells>> grids;
        const std::vector<Item> items = itemsOf(scenario, grids);
        const double egoReach = 0.5 * std::hypot(v.length, v.width);
        for (std::size_t i = 1; i < trajectory.size(); ++i)
            for (const Item &item : items)
                if (std::string why =
                        proveInterval(item, trajectory[i - 1], trajectory[i], egoReach, options.proofResolution, v);
                    !why.empty())
                    return why;
        return "";
    }

    double minimumRowClearance(const Scenario &scenario, const Trajectory &trajectory)
    {
        std::vector<std::unique_ptr<GridCells>> grids;
        const std::vector<Item> items = itemsOf(scenario, grids);
        double d = INF;
        for (const TrajectorySample &r : trajectory)
        {
            const Quad q = rectangle(Point(r.x, r.y), r.theta, scenario.vehicle.length, scenario.vehicle.width);
            for (std::size_t k = 1; k < items.size(); ++k) // items[0] is the bounds
                d = std::min(d, items[k].clearance(q, r.t));
        }
        return d;
    }

    Scenario scenarioForPath(const GeometricPath &path, const VehicleParams &vehicle, double startSpeed,
                             const std::vector<MovingObstacle> &moving)
    {
        Scenario sc;
        sc.vehicle = vehicle;
        sc.bounds = {-1e3, -1e3, 1e3, 1e3};
        sc.start.pose = path.front().pose;
        sc.start.kappa = path.front().kappa;
        sc.start.v = startSpeed;
        sc.goal.pose = path.back().pose;
        sc.goal.positionTolerance = 1e-3;
        sc.goal.headingTolerance = 1e-3;
        sc.movingObstacles = moving;
        return sc;
    }

    Scenario withCornerProbe(const Scenario &scenario, const TrajectorySample &row, bool moving)
    {
        const Point u(std::cos(row.theta), std::sin(row.theta)), n(-u.y(), u.x());
        const Point corner = Point(row.x, row.y) + 0.5 * scenario.vehicle.length * u + 0.5 * scenario.vehicle.width * n;
        const Point probe = corner + 0.04 * (u + n).normalized();
        Scenario out = scenario;
        if (!moving)
        {
            out.staticObstacles.emplace_back(DiskObstacle{probe, 0.05});
            return out;
        }
        MovingObstacle passer;
        passer.id = "probe";
        passer.shape = ObstacleShape::disk(0.05);
        passer.trajectory = ScriptedTrajectory(std::vector<Waypoint>{{row.t - 1.0, {probe.x() + 1e3, probe.y(), 0.0}},
                                                                     {row.t, {probe.x(), probe.y(), 0.0}},
                                                                     {row.t + 1.0, {probe.x() - 1e3, probe.y(), 0.0}}});
        out.movingObstacles.push_back(passer);
        return out;
    }

    std::vector<MovingObstacle> movingObstaclesFromCsv(const std::string &path, const Scenario &scenario)
    {
        std::ifstream in(path);
        if (!in)
            throw std::runtime_error(path + ": cannot be read");
        std::string line;
        if (!std::getline(in, line) || line != "t,id,x,y,theta")
            throw std::runtime_error(path + ":1: the header is not 't,id,x,y,theta'");
        std::map<std::string, std::vector<Waypoint>> scripts;
        for (int number = 2; std::getline(in, line); ++number)
        {
            std::istringstream fields(line);
            std::string t, id, x, y, theta;
            if (!std::getline(fields, t, ',') || !std::getline(fields, id, ',') || !std::getline(fields, x, ',') ||
                !std::getline(fields, y, ',') || !std::getline(fields, theta))
                throw std::runtime_error(path + ":" + std::to_string(number) + ": not five fields");
            try
            {
                scripts[id].push_back({std::stod(t), {std::stod(x), std::stod(y), std::stod(theta)}});
            }
            catch (const std::exception &)
            {
                throw std::runtime_error(path + ":" + std::to_string(number) + ": not a number");
            }
        }
        std::vector<MovingObstacle> out;
        for (auto &[id, waypoints] : scripts)
        {
            const auto same = std::find_if(scenario.movingObstacles.begin(), scenario.movingObstacles.end(),
                                           [&id = id](const MovingObstacle &o) { return o.id == id; });
            if (same == scenario.movingObstacles.end())
                throw std::runtime_error(path + ": obstacle '" + id + "' is not in the scenario");
            MovingObstacle o;
            o.id = id;
            o.shape = same->shape;
            o.trajectory = ScriptedTrajectory(std::move(waypoints));
            out.push_back(std::move(o));
        }
        return out;
    }
} // namespace lastmile::test
