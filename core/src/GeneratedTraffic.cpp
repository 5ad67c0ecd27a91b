#include "lastmile/core/GeneratedTraffic.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "WorldRandom.h"
#include "WorldShapes.h"
#include "lastmile/core/GeneratedWorlds.h"
#include "lastmile/core/Geometry2D.h"

namespace lastmile
{
    using detail::addBox;
    using detail::addTurnedBox;
    using detail::uniform;
    using detail::uniformInt;
    using detail::unit;
    using Vec = Eigen::Vector2d;
    using G = GeneratedTraffic;

    namespace
    {
        constexpr double SIDEWALK = 2.5;    ///< m beside a road
        constexpr double EXIT = 12.0;       ///< m beyond the bounds where leaving movers end
        constexpr double TURN_RADIUS = 6.0; ///< m, of the ego's witness turns and of turning cars
        constexpr double ROUTE_HALF = 1.5;  ///< m, the witness corridor's half width
        constexpr double SAMPLE_DT = 0.02;  ///< s between the admission check's samples
        constexpr int MAX_ATTEMPTS = 40;    ///< mover candidates per scenario
        constexpr double TURN_LENGTH = 1.0; ///< m, a mover's body turns to a new leg's direction within this

        bool chance(std::mt19937_64 &rng, double p)
        {
            return unit(rng) < p;
        }

        /** Points of the arc about \e centre of \e radius from angle a0 to a1, about every metre (a0 excluded). */
        std::vector<Vec> arc(const Vec &centre, double radius, double a0, double a1)
        {
            const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * radius)));
            std::vector<Vec> pts;
            for (int k = 1; k <= n; ++k)
            {
                const double a = a0 + (a1 - a0) * k / n;
                pts.emplace_back(centre + radius * Vec(std::cos(a), std::sin(a)));
            }
            return pts;
        }

        /** A mover's waypoints, leg by leg; the body heading follows the motion unless it backs. */
        class MoverScript
        {
        public:
            MoverScript(const Vec &start, double heading, double startTime)
                : waypoints_{{startTime, {start.x(), start.y(), heading}}}
            {
            }

            Vec position() const { return {waypoints_.back().pose.x, waypoints_.back().pose.y}; }
            double heading() const { return waypoints_.back().pose.theta; }

            /**
             * Drives forward to \e p at \e speed, facing the way it goes: the body turns to the leg's
             * direction over its first TURN_LENGTH metres (at most half of it), then keeps it (between
             * waypoints a heading turns linearly, so without that waypoint a car would crab along the
             * whole leg).
             */
            void driveTo(const Vec &p, double speed)
            {
                const Vec d = p - position();
                const double length = d.norm();
                if (length < 1e-6)
                    return;
                const double heading = std::atan2(d.y(), d.x());
                if (waypoints_.size() == 1)
                    waypoints_.front().pose.theta = heading;
                const double turn = std::min(TURN_LENGTH, 0.5 * length);
                if (std::abs(angleDifference(heading, this->heading())) > 1e-9)
                    push(turn / speed, position() + d * (turn / length), heading);
                push((p - position()).norm() / speed, p, heading);
            }

            void follow(const std::vector<Vec> &points, double speed)
            {
                for (const Vec &p : points)
                    driveTo(p, speed);
            }

            /** Backs to \e p at \e speed: the body keeps its heading. */
            void backTo(const Vec &p, double speed) { push((p - position()).norm() / speed, p, heading()); }

            void wait(double seconds) { push(seconds, position(), heading()); }

            /** Turns on the spot to \e heading in \e seconds (a pedestrian turning back). */
            void face(double heading, double seconds) { push(seconds, position(), heading); }

            MovingObstacle finish(const std::string &id, const ObstacleShape &shape) const
            {
                return {id, shape, ScriptedTrajectory(waypoints_)};
            }

        private:
            void push(double dt, const Vec &p, double heading)
            {
                waypoints_.push_back(
                    {waypoints_.back().t + std::max(dt, 1e-3), {p.x(), p.y(), normalizeAngle(heading)}});
            }

            std::vector<Waypoint> waypoints_;
        };

        double carSpeed(std::mt19937_64 &rng)
        {
            return uniform(rng, 1.5, 4.0);
        }
        double walkSpeed(std::mt19937_64 &rng)
        {
            return uniform(rng, 0.8, 1.6);
        }
        double startTime(std::mt19937_64 &rng)
        {
            return uniform(rng, 0.0, 15.0);
        }
        ObstacleShape carShape()
        {
            return ObstacleShape::box(G::CAR_LENGTH, G::CAR_WIDTH);
        }
        ObstacleShape walkerShape(std::mt19937_64 &rng)
        {
            return ObstacleShape::disk(uniform(rng, 0.3, 0.4));
        }

        /** Drives through \e points: sometimes stopping on the way and going again, sometimes speeding up. */
        void driveStopAndGo(std::mt19937_64 &rng, MoverScript &car, const std::vector<Vec> &points, double speed)
        {
            const std::size_t stopAt =
                chance(rng, 0.5) ? static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(points.size()) - 1))
                                 : points.size();
            const double faster = chance(rng, 0.3) ? uniform(rng, 1.3, 1.8) : 1.0;
            for (std::size_t i = 0; i < points.size(); ++i)
            {
                car.driveTo(points[i], std::min(5.0, i * 2 >= points.size() ? speed * faster : speed));
                if (i == stopAt)
                    car.wait(uniform(rng, 1.0, 5.0));
            }
        }

        /** A straight line from \e a to \e b as points every \e step metres (b included). */
        std::vector<Vec> line(const Vec &a, const Vec &b, double step = 5.0)
        {
            const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
            std::vector<Vec> pts;
            for (int k = 1; k <= n; ++k)
                pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
            return pts;
        }

        /**
         * A pedestrian from \e from towards \e to: straight, or stopping part of the way (hesitating)
         * and going on, or stopping there and turning back to \e from.
         */
        MovingObstacle walker(std::mt19937_64 &rng, const std::string &id, const Vec &from, const Vec &to)
        {
            MoverScript w(from, std::atan2(to.y() - from.y(), to.x() - from.x()), startTime(rng));
            const double speed = walkSpeed(rng);
            const double behaviour = unit(rng);
            const Vec midway = from + uniform(rng, 0.25, 0.75) * (to - from);
            if (behaviour < 0.3)
                w.driveTo(to, speed);
            else
            {
                w.driveTo(midway, speed);
                w.wait(uniform(rng, 0.5, 5.0));
                if (behaviour < 0.7)
                    w.driveTo(to, speed * uniform(rng, 0.8, 1.3));
                else
                {
                    w.face(w.heading() + M_PI, 0.6);
                    w.driveTo(from, speed);
                }
            }
            return w.finish(id, walkerShape(rng));
        }

        /** The ego's start footprint. */
        RectangleCorners startFootprint(const Scenario &sc)
        {
            return orientedRectangle(sc.start.pose, sc.vehicle.length, sc.vehicle.width);
        }

        /** Distance from the mover's exact shape at \e pose to the rectangle \e r. */
        double shapeDistance(const ObstacleShape &shape, const Pose2 &pose, const RectangleCorners &r)
        {
            if (shape.type == ObstacleShape::Type::Disk)
                return polygonDiskDistance(r, {pose.x, pose.y}, shape.radius);
            return polygonPolygonDistance(r, orientedRectangle(pose, shape.length, shape.width));
        }

        /** Radius of the smallest disk about the pose containing the shape. */
        double reach(const ObstacleShape &shape)
        {
            return shape.type == ObstacleShape::Type::Disk ? shape.radius : 0.5 * std::hypot(shape.length, shape.width);
        }

        /**
         * The last time \e mover is within the route's corridor (plus its reach and CLEAR_MARGIN), or a
         * negative number when it never is; NaN when it breaks the promise: it comes within
         * CLEAR_MARGIN of the start footprint, or it ends inside the corridor.
         */
        double lastTimeInCorridor(const MovingObstacle &mover, const Scenario &sc, const TrafficRoute &route)
        {
            const RectangleCorners start = startFootprint(sc);
            const double corridor = route.halfWidth + reach(mover.shape) + G::CLEAR_MARGIN;
            const double tEnd = mover.trajectory.waypoints().back().t;
            double last = -1.0;
            for (double t = 0.0;; t += SAMPLE_DT)
            {
                const double tt = std::min(t, tEnd);
                const Pose2 pose = mover.trajectory.poseAt(tt);
                if (shapeDistance(mover.shape, pose, start) <= G::CLEAR_MARGIN)
                    return NAN;
                if (distanceToPolyline({pose.x, pose.y}, route.centreline) < corridor)
                {
                    if (tt >= tEnd)
                        return NAN; // it stays there
                    last = tt;
                }
                if (tt >= tEnd)
                    return last;
            }
        }

        double polylineLength(const std::vector<Vec> &line)
        {
            double length = 0.0;
            for (std::size_t i = 1; i < line.size(); ++i)
                length += (line[i] - line[i - 1]).norm();
            return length;
        }

        /** What a layout builder gives: the static world, the route, and a maker of mover candidates. */
        struct Layout
        {
            Scenario scenario;
            std::vector<Vec> route;
            std::function<MovingObstacle(std::mt19937_64 &, const std::string &)> mover;
        };

        Scenario baseScenario(TrafficLayout layout, std::uint64_t seed)
        {
            Scenario sc;
            sc.name = std::string(toString(layout)) + "_" + std::to_string(seed);
            sc.vehicle.maxCurvatureRate = GeneratedWorlds::MAX_CURVATURE_RATE;
            sc.goal.positionTolerance = 0.5;
            sc.goal.headingTolerance = 0.1;
            return sc;
        }

        void setStartGoal(Scenario &sc, const Vec &start, double startHeading, const Vec &goal, double goalHeading)
        {
            sc.start.pose = {start.x(), start.y(), startHeading};
            sc.goal.pose = {goal.x(), goal.y(), goalHeading};
        }

        /** Cars along a lane from \e a to \e b (an exit), stopping and going or speeding up. */
        MovingObstacle laneCar(std::mt19937_64 &rng, const std::string &id, const std::vector<Vec> &points)
        {
            MoverScript car(points.front(), 0.0, startTime(rng));
            driveStopAndGo(rng, car, std::vector<Vec>(points.begin() + 1, points.end()), carSpeed(rng));
            return car.finish(id, carShape());
        }

        std::vector<Vec> joined(std::vector<Vec> a, const std::vector<Vec> &b)
        {
            a.insert(a.end(), b.begin(), b.end());
            return a;
        }

        Layout straightRoad(std::mt19937_64 &rng, Scenario sc)
        {
            const double L = uniform(rng, 60.0, 90.0), lw = uniform(rng, 3.2, 3.8);
            sc.description = "Generated: a two-lane road with sidewalks, cars and pedestrians";
            sc.bounds = {0.0, -lw - SIDEWALK, L, lw + SIDEWALK};
            const double ego = -0.5 * lw, other = 0.5 * lw;
            setStartGoal(sc, {6.0, ego}, 0.0, {L - 6.0, ego}, 0.0);
            Layout out{sc, {{6.0, ego}, {L - 6.0, ego}}, {}};
            out.mover = [L, lw, ego, other](std::mt19937_64 &r, const std::string &id)
            {
                const double kind = unit(r);
                if (kind < 0.25) // oncoming
                    return laneCar(r, id,
                                   joined({{L + uniform(r, 0.0, 20.0), other}}, line({L, other}, {-EXIT, other})));
                if (kind < 0.45) // ahead in the ego's lane, leaving at the far end
                {
                    const double x0 = uniform(r, 14.0, L - 20.0);
                    return laneCar(r, id, joined({{x0, ego}}, line({x0, ego}, {L + EXIT, ego})));
                }
                if (kind < 0.6) // overtakes in the other lane and cuts in ahead
                {
                    const double x0 = uniform(r, -10.0, 2.0), xc = uniform(r, 20.0, L - 25.0);
                    return laneCar(r, id,
                                   joined(joined({{x0, other}}, line({x0, other}, {xc, other})),
                                          line({xc + 8.0, ego}, {L + EXIT, ego})));
                }
                const double xc = uniform(r, 12.0, L - 8.0), side = chance(r, 0.5) ? 1.0 : -1.0;
                return walker(r, id, {xc, side * (lw + 1.2)}, {xc + uniform(r, -6.0, 6.0), -side * (lw + 1.2)});
            };
            return out;
        }

        Layout oneLanePassage(std::mt19937_64 &rng, Scenario sc)
        {
            const double L = uniform(rng, 70.0, 100.0), lw = uniform(rng, 3.2, 3.8);
            const double p0 = uniform(rng, 28.0, 36.0), p1 = p0 + uniform(rng, 15.0, 25.0);
            const double wp = uniform(rng, 3.6, 4.2);
            sc.description = "Generated: a two-lane road narrowed to one lane, oncoming cars that come through";
            sc.bounds = {0.0, -lw - SIDEWALK, L, lw + SIDEWALK};
            addBox(sc, p0, 0.5 * wp, p1, lw + SIDEWALK + 1.0);
            addBox(sc, p0, -lw - SIDEWALK - 1.0, p1, -0.5 * wp);
            const double ego = -0.5 * lw, other = 0.5 * lw;
            setStartGoal(sc, {6.0, ego}, 0.0, {L - 6.0, ego}, 0.0);
            const std::vector<Vec> route{{6.0, ego},      {p0 - 12.0, ego}, {p0 - 2.0, 0.0},
                                         {p1 + 2.0, 0.0}, {p1 + 12.0, ego}, {L - 6.0, ego}};
            Layout out{sc, route, {}};
            out.mover = [L, lw, p0, p1, ego, other](std::mt19937_64 &r, const std::string &id)
            {
                const double kind = unit(r);
                if (kind < 0.5) // oncoming through the passage; leaves, or turns off to a side
                {
                    std::vector<Vec> pts =
                        joined({{L + uniform(r, 0.0, 15.0), other}},
                               {{p1 + 12.0, other}, {p1 + 2.0, 0.0}, {p0 - 2.0, 0.0}, {p0 - 12.0, other}});
                    if (chance(r, 0.5))
                        pts = joined(pts, line(pts.back(), {-EXIT, other}));
                    else
                    {
                        const double xd = uniform(r, 10.0, std::max(10.5, p0 - 20.0)),
                                     side = chance(r, 0.5) ? 1.0 : -1.0;
                        pts = joined(pts, {{xd + 6.0, other}, {xd, side * (lw + 1.0)}, {xd, side * (lw + 4.5)}});
                    }
                    return laneCar(r, id, pts);
                }
                if (kind < 0.7) // ahead of the ego, through the passage and away
                {
                    const double x0 = uniform(r, 14.0, p0 - 14.0);
                    return laneCar(r, id,
                                   {{x0, ego},
                                    {p0 - 12.0, ego},
                                    {p0 - 2.0, 0.0},
                                    {p1 + 2.0, 0.0},
                                    {p1 + 12.0, ego},
                                    {L + EXIT, ego}});
                }
                const double xc = chance(r, 0.5) ? uniform(r, 12.0, p0 - 3.0) : uniform(r, p1 + 3.0, L - 8.0);
                const double side = chance(r, 0.5) ? 1.0 : -1.0;
                return walker(r, id, {xc, side * (lw + 1.2)}, {xc + uniform(r, -4.0, 4.0), -side * (lw + 1.2)});
            };
            return out;
        }

        Layout junction(std::mt19937_64 &rng, Scenario sc)
        {
            const double A = uniform(rng, 30.0, 40.0), lw = uniform(rng, 3.2, 3.8), s = lw + SIDEWALK;
            sc.description = "Generated: a junction of two two-lane roads between building blocks";
            sc.bounds = {0.0, -A, 2.0 * A, A};
            addBox(sc, -1.0, s, A - s, A + 1.0);
            addBox(sc, A + s, s, 2.0 * A + 1.0, A + 1.0);
            addBox(sc, -1.0, -A - 1.0, A - s, -s);
            addBox(sc, A + s, -A - 1.0, 2.0 * A + 1.0, -s);
            const double ego = -0.5 * lw;
            const int turn = uniformInt(rng, 0, 2); // 0 straight on, 1 right, 2 left
            std::vector<Vec> route{{6.0, ego}};
            if (turn == 0)
            {
                route.push_back({2.0 * A - 6.0, ego});
                setStartGoal(sc, route.front(), 0.0, route.back(), 0.0);
            }
            else
            {
                const double sign = turn == 1 ? -1.0 : 1.0; // right turns south, left turns north
                const double laneX = A + sign * 0.5 * lw;   // the lane driven away in
                const Vec centre(laneX - TURN_RADIUS, ego + sign * TURN_RADIUS);
                route.push_back({centre.x(), ego});
                route = joined(route, arc(centre, TURN_RADIUS, -sign * M_PI / 2.0, 0.0));
                route.push_back({laneX, sign * (A - 6.0)});
                setStartGoal(sc, route.front(), 0.0, route.back(), sign * M_PI / 2.0);
            }
            Layout out{sc, route, {}};
            out.mover = [A, lw, s](std::mt19937_64 &r, const std::string &id)
            {
                const double kind = unit(r);
                if (kind < 0.4) // crossing traffic, going on or turning at the junction, stopping there first
                {
                    const double dir = chance(r, 0.5) ? 1.0 : -1.0; // +1 north-bound
                    const double x = A + dir * 0.5 * lw;
                    std::vector<Vec> pts{{x, -dir * (A + uniform(r, 0.0, 15.0))}, {x, -dir * (s + 2.0)}};
                    if (chance(r, 0.5))
                        pts.push_back({x, dir * (A + EXIT)});
                    else
                    {
                        const double east = chance(r, 0.5) ? 1.0 : -1.0;    // leaves east or west
                        const double y = east > 0.0 ? -0.5 * lw : 0.5 * lw; // the lane of that direction
                        pts = joined(pts, {{x + east * 2.0, y}, {east > 0.0 ? 2.0 * A + EXIT : -EXIT, y}});
                    }
                    return laneCar(r, id, pts);
                }
                if (kind < 0.6) // oncoming on the ego's road, going on or turning across its lane
                {
                    const double y = 0.5 * lw;
                    std::vector<Vec> pts{{2.0 * A + uniform(r, 0.0, 15.0), y}, {A + s + 2.0, y}};
                    pts.push_back(chance(r, 0.5) ? Vec(-EXIT, y) : Vec(A - 0.5 * lw, -s));
                    if (pts.back().x() > 0.0)
                        pts.push_back({A - 0.5 * lw, -A - EXIT});
                    return laneCar(r, id, pts);
                }
                // Pedestrians on a crossing next to the junction, over either road.
                const double offset = (chance(r, 0.5) ? 1.0 : -1.0) * uniform(r, lw + 1.0, lw + 4.0);
                const double side = chance(r, 0.5) ? 1.0 : -1.0;
                if (chance(r, 0.5))
                    return walker(r, id, {A + offset, side * (lw + 1.2)},
                                  {A + offset + uniform(r, -3.0, 3.0), -side * (lw + 1.2)});
                return walker(r, id, {A + side * (lw + 1.2), offset},
                              {A - side * (lw + 1.2), offset + uniform(r, -3.0, 3.0)});
            };
            return out;
        }

        Layout parkingAisle(std::mt19937_64 &rng, Scenario sc)
        {
            const int bays = uniformInt(rng, 8, 14);
            const double bw = uniform(rng, 2.6, 3.0), aw = uniform(rng, 6.5, 8.0), depth = 5.0;
            const double occupancy = uniform(rng, 0.5, 0.8), rowLength = bays * bw;
            sc.description = "Generated: a two-way parking aisle, cars pulling out, pedestrians between the rows";
            sc.bounds = {-8.0, -depth - 1.0, rowLength + 8.0, aw + depth + 1.0};
            std::vector<Vec> free; // centres of the empty bays, 2.5 m deep into them
            for (int row = 0; row < 2; ++row)
                for (int k = 0; k < bays; ++k)
                {
                    const double x = (k + 0.5) * bw, y = row == 0 ? -0.5 * depth : aw + 0.5 * depth;
                    if (chance(rng, occupancy))
                        addTurnedBox(sc, {x + uniform(rng, -0.15, 0.15), y}, M_PI / 2.0 + uniform(rng, -0.05, 0.05),
                                     4.4, 1.8);
                    else
                        free.push_back({x, y});
                }
            const double ego = 0.5 * aw - 1.6, other = 0.5 * aw + 1.6;
            setStartGoal(sc, {-4.0, ego}, 0.0, {rowLength + 4.0, ego}, 0.0);
            Layout out{sc, {{-4.0, ego}, {rowLength + 4.0, ego}}, {}};
            out.mover = [free, aw, rowLength, other](std::mt19937_64 &r, const std::string &id)
            {
                const double kind = unit(r);
                if (kind < 0.3 && !free.empty()) // pulls out of an empty bay backwards, then drives off
                {
                    const Vec bay = free[static_cast<std::size_t>(uniformInt(r, 0, static_cast<int>(free.size()) - 1))];
                    const double into = bay.y() < 0.0 ? -M_PI / 2.0 : M_PI / 2.0; // nose into the bay
                    MoverScript car(bay, into, startTime(r));
                    car.wait(uniform(r, 0.0, 3.0));
                    const double laneY = chance(r, 0.5) ? other : aw - other;
                    car.backTo({bay.x(), laneY}, 1.0);
                    const double east = chance(r, 0.5) ? 1.0 : -1.0;
                    car.face(east > 0.0 ? 0.0 : M_PI, 2.0);
                    driveStopAndGo(r, car, line({bay.x(), laneY}, {east > 0.0 ? rowLength + EXIT : -EXIT, laneY}),
                                   carSpeed(r) * 0.6);
                    return car.finish(id, carShape());
                }
                if (kind < 0.55) // oncoming along the aisle
                    return laneCar(r, id, {{rowLength + uniform(r, 4.0, 15.0), other}, {-EXIT, other}});
                const auto pick = [&r](const std::vector<Vec> &bays)
                { return bays[static_cast<std::size_t>(uniformInt(r, 0, static_cast<int>(bays.size()) - 1))]; };
                std::vector<Vec> south, north;
                for (const Vec &b : free)
                    (b.y() < 0.0 ? south : north).push_back(b);
                if (!south.empty() && !north.empty()) // from an empty bay to one across the aisle
                    return chance(r, 0.5) ? walker(r, id, pick(south), pick(north))
                                          : walker(r, id, pick(north), pick(south));
                const double x = uniform(r, 2.0, rowLength);
                return walker(r, id, {x, -1.0}, {x + uniform(r, -3.0, 3.0), aw + 1.0});
            };
            return out;
        }

        Layout openPlaza(std::mt19937_64 &rng, Scenario sc)
        {
            const double S = uniform(rng, 35.0, 50.0);
            sc.description = "Generated: an open plaza with planters, people crossing it in every direction";
            sc.bounds = {0.0, 0.0, S, S};
            const Vec start(4.0, uniform(rng, 8.0, S - 8.0)), goal(S - 4.0, uniform(rng, 8.0, S - 8.0));
            const double heading = std::atan2(goal.y() - start.y(), goal.x() - start.x());
            setStartGoal(sc, start, heading, goal, heading);
            const std::vector<Vec> route{start, goal};
            const int planters = uniformInt(rng, 2, 6);
            for (int k = 0, tries = 0; k < planters && tries < 100; ++tries)
            {
                const Vec c(uniform(rng, 2.0, S - 2.0), uniform(rng, 2.0, S - 2.0));
                const double radius = uniform(rng, 0.5, 1.5);
                if (distanceToPolyline(c, route) < ROUTE_HALF + radius + 1.5)
                    continue;
                sc.staticObstacles.emplace_back(std::in_place_type<DiskObstacle>, DiskObstacle{c, radius});
                ++k;
            }
            Layout out{sc, route, {}};
            out.mover = [S](std::mt19937_64 &r, const std::string &id)
            {
                const auto edgePoint = [&r, S](double beyond)
                {
                    const double u = uniform(r, 0.0, S);
                    switch (uniformInt(r, 0, 3))
                    {
                    case 0:
                        return Vec(u, -beyond);
                    case 1:
                        return Vec(u, S + beyond);
                    case 2:
                        return Vec(-beyond, u);
                    default:
                        return Vec(S + beyond, u);
                    }
                };
                if (chance(r, 0.2)) // a car across the plaza
                {
                    const Vec a = edgePoint(5.0), b = edgePoint(EXIT);
                    return laneCar(r, id, joined({a}, line(a, b)));
                }
                const Vec a = chance(r, 0.5) ? edgePoint(1.0) : Vec(uniform(r, 2.0, S - 2.0), uniform(r, 2.0, S - 2.0));
                return walker(r, id, a,
                              chance(r, 0.5) ? edgePoint(3.0)
                                             : Vec(uniform(r, 2.0, S - 2.0), uniform(r, 2.0, S - 2.0)));
            };
            return out;
        }

        Layout makeLayout(TrafficLayout layout, std::mt19937_64 &rng, Scenario sc)
        {
            switch (layout)
            {
            case TrafficLayout::StraightRoad:
                return straightRoad(rng, std::move(sc));
            case TrafficLayout::Junction:
                return junction(rng, std::move(sc));
            case TrafficLayout::OneLanePassage:
                return oneLanePassage(rng, std::move(sc));
            case TrafficLayout::ParkingAisle:
                return parkingAisle(rng, std::move(sc));
            case TrafficLayout::OpenPlaza:
                break;
            }
            return openPlaza(rng, std::move(sc));
        }
    } // namespace

    const char *toString(TrafficLayout layout)
    {
        switch (layout)
        {
        case TrafficLayout::StraightRoad:
            return "straight_road";
        case TrafficLayout::Junction:
            return "junction";
        case TrafficLayout::OneLanePassage:
            return "one_lane_passage";
        case TrafficLayout::ParkingAisle:
            return "parking_aisle";
        case TrafficLayout::OpenPlaza:
            break;
        }
        return "open_plaza";
    }

    double distanceToPolyline(const Eigen::Vector2d &p, const std::vector<Eigen::Vector2d> &line)
    {
        if (line.size() == 1)
            return (p - line.front()).norm();
        double best = INFINITY;
        for (std::size_t i = 1; i < line.size(); ++i)
            best = std::min(best, pointSegmentDistance(p, line[i - 1], line[i]));
        return best;
    }

    TrafficScenario makeTrafficScenario(TrafficLayout layout, std::uint64_t seed)
    {
        std::mt19937_64 rng(seed);
        Layout world = makeLayout(layout, rng, baseScenario(layout, seed));
        TrafficScenario out{std::move(world.scenario), layout, {world.route, ROUTE_HALF, 0.0}};
        Scenario &sc = out.scenario;
        sc.sensing.seed = static_cast<std::uint64_t>(uniformInt(rng, 1, 1000000));
        const int wanted = uniformInt(rng, G::MIN_MOVERS, G::MAX_MOVERS);
        for (int attempt = 0; attempt < MAX_ATTEMPTS && static_cast<int>(sc.movingObstacles.size()) < wanted; ++attempt)
        {
            MovingObstacle mover = world.mover(rng, "mover" + std::to_string(sc.movingObstacles.size() + 1));
            const double last = lastTimeInCorridor(mover, sc, out.route);
            if (std::isnan(last))
                continue;
            out.route.clearFrom = std::max(out.route.clearFrom, last + SAMPLE_DT);
            sc.movingObstacles.push_back(std::move(mover));
        }
        sc.timeLimit = std::ceil(
            out.route.clearFrom +
            polylineLength(out.route.centreline) / (G::ROUTE_SPEED_FRACTION * sc.vehicle.maxSpeed) + G::TIME_SLACK);
        return out;
    }

    TrafficScenario makeTrafficScenario(std::uint64_t seed)
    {
        return makeTrafficScenario(static_cast<TrafficLayout>(seed % TRAFFIC_LAYOUT_COUNT), seed);
    }
} // namespace lastmile
