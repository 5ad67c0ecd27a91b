#include "lastmile/ompl_ext/collision/CollisionWorld.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include "lastmile/core/Geometry2D.h"
#include "lastmile/core/GridRectangles.h"
#include "lastmile/ompl_ext/collision/PolygonTriangulation.h"

namespace lastmile
{
    namespace
    {
        /** Obstacle prisms span z in [-PRISM_HALF_HEIGHT, PRISM_HALF_HEIGHT]; any height works, the
         *  query spheres sit at z = 0. */
        constexpr double PRISM_HALF_HEIGHT = 1.0;

        /** GJK stopping tolerance: FCL's default 1e-6 leaves distance errors near 1e-3 m on prisms;
         *  1e-12 measured ~1e-9 m. */
        constexpr double DISTANCE_TOLERANCE = 1e-12;

        /** Inflations tried at a motion sample beyond the margin, m, largest first: a sample free with
         *  inflation r proves r / L of arc on either side free (see isMotionValid()). */
        constexpr double COVER_INFLATIONS[2] = {0.5, 0.1};

        /** Worlds of at most this many pieces, all spheres, are asked without FCL (see SphereSet). */
        constexpr std::size_t DIRECT_SPHERE_LIMIT = 32;

        /** Cells per axis of the obstacle-box grid at most, and its smallest cell, m (see ObstacleBoxGrid). */
        constexpr int BOX_GRID_MAX_CELLS = 128;
        constexpr double BOX_GRID_MIN_CELL = 0.25;

        using Object = fcl::CollisionObjectd;

        /**
         * Which cells of a grid over the obstacles' bounding boxes (their FCL AABBs, x and y) touch at least
         * one box, with summed counts so that any rectangle of cells is asked in O(1). A query circle whose
         * box shares no cell with an obstacle box overlaps no obstacle box, so FCL's broadphase would
         * never reach its narrow phase and would answer "free": mayCollide() false gives FCL's answer
         * without asking it. Cell indices come from one monotone expression (floor((v - origin) / cell)),
         * so a point common to two boxes lies in a cell of both ranges, rounding included.
         */
        class ObstacleBoxGrid
        {
        public:
            void build(const std::vector<std::unique_ptr<Object>> &objects)
            {
                if (objects.empty())
                    return;
                Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
                for (const auto &object : objects)
                {
                    const fcl::AABBd &box = object->getAABB();
                    lo = lo.cwiseMin(box.min_.head<2>());
                    hi = hi.cwiseMax(box.max_.head<2>());
                }
                if (!lo.allFinite() || !hi.allFinite())
                    return; // no grid: every query goes to FCL
                lo_ = lo;
                hi_ = hi;
                cell_ = std::max(BOX_GRID_MIN_CELL, (hi - lo).maxCoeff() / BOX_GRID_MAX_CELLS);
                nx_ = cellIndex(hi.x(), lo.x()) + 1;
                ny_ = cellIndex(hi.y(), lo.y()) + 1;
                // Occupied cells by a 2-D difference array, then the summed-area table of occupancy.
                std::vector<int> cover(static_cast<std::size_t>((nx_ + 1) * (ny_ + 1)), 0);
                const auto at = [&](std::vector<int> &v, int i, int j) -> int & { return v[j * (nx_ + 1) + i]; };
                for (const auto &object : objects)
                {
                    const fcl::AABBd &box = object->getAABB();
                    const int i0 = cellIndex(box.min_.x(), lo_.x()), i1 = cellIndex(box.max_.x(), lo_.x());
                    const int j0 = cellIndex(box.min_.y(), lo_.y()), j1 = cellIndex(box.max_.y(), lo_.y());
                    ++at(cover, i0, j0);
                    --at(cover, i1 + 1, j0);
                    --at(cover, i0, j1 + 1);
                    ++at(cover, i1 + 1, j1 + 1);
                }
                for (int j = 0; j <= ny_; ++j)
                    for (int i = 0; i <= nx_; ++i)
                        at(cover, i, j) += (i > 0 ? at(cover, i - 1, j) : 0) + (j > 0 ? at(cover, i, j - 1) : 0) -
                                           (i > 0 && j > 0 ? at(cover, i - 1, j - 1) : 0);
                sums_.assign(static_cast<std::size_t>((nx_ + 1) * (ny_ + 1)), 0);
                for (int j = 0; j < ny_; ++j)
                    for (int i = 0; i < nx_; ++i)
                        at(sums_, i + 1, j + 1) =
                            (at(cover, i, j) > 0 ? 1 : 0) + at(sums_, i, j + 1) + at(sums_, i + 1, j) - at(sums_, i, j);
                ready_ = true;
            }

            /** False only when the box of the circle (\e centre, \e radius) overlaps no obstacle box. */
            bool mayCollide(const Eigen::Vector2d &centre, double radius) const
            {
                if (!ready_)
                    return true;
                // A hair wider than FCL's own box of the query sphere (it rounds its sums differently).
                const double pad = radius + 1e-9 * (1.0 + centre.cwiseAbs().maxCoeff() + radius);
                const Eigen::Vector2d qlo = centre.array() - pad, qhi = centre.array() + pad;
                if (!(qhi.x() >= lo_.x() && qlo.x() <= hi_.x() && qhi.y() >= lo_.y() && qlo.y() <= hi_.y()))
                    return !(centre.allFinite() && std::isfinite(pad)); // outside every box (NaN: ask FCL)
                const int i0 = std::max(0, cellIndex(qlo.x(), lo_.x())),
                          i1 = std::min(nx_ - 1, cellIndex(qhi.x(), lo_.x()));
                const int j0 = std::max(0, cellIndex(qlo.y(), lo_.y())),
                          j1 = std::min(ny_ - 1, cellIndex(qhi.y(), lo_.y()));
                const auto sum = [&](int i, int j) { return sums_[static_cast<std::size_t>(j * (nx_ + 1) + i)]; };
                return sum(i1 + 1, j1 + 1) - sum(i0, j1 + 1) - sum(i1 + 1, j0) + sum(i0, j0) > 0;
            }

        private:
            int cellIndex(double v, double origin) const
            {
                const double c = std::floor((v - origin) / cell_);
                return static_cast<int>(std::clamp(c, -1.0, static_cast<double>(BOX_GRID_MAX_CELLS + 1)));
            }

            bool ready_{false};
            Eigen::Vector2d lo_{Eigen::Vector2d::Zero()}, hi_{Eigen::Vector2d::Zero()};
            double cell_{1.0};
            int nx_{0}, ny_{0};
            std::vector<int> sums_; ///< (nx + 1) x (ny + 1) summed occupancy, row j, column i
        };

        std::string obstacleLabel(std::size_t index, const char *type)
        {
            return "CollisionWorld: static obstacle " + std::to_string(index) + " (" + type + "): ";
        }

        bool isSize(double v)
        {
            return std::isfinite(v) && v >= 0.0;
        }

        std::unique_ptr<Object> sphereAt(const std::shared_ptr<fcl::CollisionGeometryd> &geometry,
                                         const Eigen::Vector2d &centre)
        {
            fcl::Transform3d tf = fcl::Transform3d::Identity();
            tf.translation() = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
            return std::make_unique<Object>(geometry, tf);
        }

        std::unique_ptr<Object> prismOf(const Triangle2 &t)
        {
            auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
            for (double z : {-PRISM_HALF_HEIGHT, PRISM_HALF_HEIGHT})
                for (const auto &p : t)
                    vertices->emplace_back(p.x(), p.y(), z);
            // Faces counter-clockwise seen from outside; t itself is counter-clockwise seen from +z.
            auto faces = std::make_shared<std::vector<int>>(
                std::vector<int>{3, 0, 2, 1, 3, 3, 4, 5, 4, 0, 1, 4, 3, 4, 1, 2, 5, 4, 4, 2, 0, 3, 5});
            return std::make_unique<Object>(std::make_shared<fcl::Convexd>(vertices, 5, faces));
        }

        /** The box with corners \e lo and \e hi (opposite corners in the world) whose sides are turned by
         *  \e yaw from the axes. */
        std::unique_ptr<Object> boxOf(const Eigen::Vector2d &lo, const Eigen::Vector2d &hi, double yaw)
        {
            const Eigen::Rotation2Dd turn(yaw);
            const Eigen::Vector2d size = turn.inverse() * (hi - lo), centre = 0.5 * (lo + hi);
            fcl::Transform3d tf = fcl::Transform3d::Identity();
            tf.translation() = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
            if (yaw != 0.0)
                tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            return std::make_unique<Object>(std::make_shared<fcl::Boxd>(size.x(), size.y(), 2.0 * PRISM_HALF_HEIGHT),
                                            tf);
        }

        void validateBounds(const Bounds &b)
        {
            if (!std::isfinite(b.xmin) || !std::isfinite(b.ymin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymax))
                throw std::invalid_argument("CollisionWorld: bounds must be finite");
            if (!(b.xmin < b.xmax) || !(b.ymin < b.ymax))
                throw std::invalid_argument("CollisionWorld: bounds are empty (need xmin < xmax and ymin < ymax)");
        }
    } // namespace

    struct CollisionWorld::Impl
    {
        /** Owned pieces; the manager keeps raw pointers to them. */
        std::vector<std::unique_ptr<Object>> objects;
        fcl::DynamicAABBTreeCollisionManagerd manager;
        ObstacleBoxGrid boxes;
        /**
         * A few sphere pieces (disk worlds) as FCL's own tests see them: its broadphase reaches a piece when
         * the boxes overlap (AABB::overlap: no axis where one box's min exceeds the other's max), and its
         * sphere-sphere test (sphereSphereIntersect: collision unless |c2 - c1| > r1 + r2) decides. The
         * same expressions on the same values give FCL's answer without its tree walk and dispatch.
         */
        struct Sphere
        {
            Eigen::Vector3d centre, lo, hi;
            double radius;
        };
        std::vector<Sphere> spheres;
        bool directSpheres{false};

        void collectSpheres()
        {
            if (objects.size() > DIRECT_SPHERE_LIMIT)
                return;
            for (const auto &object : objects)
            {
                if (object->getNodeType() != fcl::GEOM_SPHERE)
                {
                    spheres.clear();
                    return;
                }
                const auto &shape = static_cast<const fcl::Sphered &>(*object->collisionGeometry());
                spheres.push_back(
                    {object->getTranslation(), object->getAABB().min_, object->getAABB().max_, shape.radius});
            }
            directSpheres = !spheres.empty();
        }

        /** FCL's answer for the query sphere (\e centre, 0) of \e radius against the sphere pieces. */
        bool hitsSphere(const Eigen::Vector2d &centre, double radius) const
        {
            const Eigen::Vector3d c(centre.x(), centre.y(), 0.0);
            // The query's box as FCL computes it: the local box (-r, r) translated.
            const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-radius) + c,
                                  hi = Eigen::Vector3d::Constant(radius) + c;
            for (const Sphere &s : spheres)
            {
                if ((lo.array() > s.hi.array()).any() || (hi.array() < s.lo.array()).any())
                    continue;
                if (!((s.centre - c).norm() > radius + s.radius))
                    return true;
            }
            return false;
        }

        void add(std::unique_ptr<Object> object) { objects.push_back(std::move(object)); }

        void addObstacle(std::size_t index, const StaticObstacle &obstacle)
        {
            if (const auto *disk = std::get_if<DiskObstacle>(&obstacle))
            {
                if (!isSize(disk->radius) || !disk->centre.allFinite())
                    throw std::invalid_argument(obstacleLabel(index, "disk") +
                                                "centre must be finite and radius finite and >= 0");
                add(sphereAt(std::make_shared<fcl::Sphered>(disk->radius), disk->centre));
            }
            else if (const auto *points = std::get_if<PointsObstacle>(&obstacle))
            {
                if (!isSize(points->radius))
                    throw std::invalid_argument(obstacleLabel(index, "points") + "radius must be finite and >= 0");
                auto sphere = std::make_shared<fcl::Sphered>(points->radius);
                for (std::size_t k = 0; k < points->points.size(); ++k)
                {
                    if (!points->points[k].allFinite())
                        throw std::invalid_argument(obstacleLabel(index, "points") + "point " + std::to_string(k) +
                                                    " is not finite");
                    add(sphereAt(sphere, points->points[k]));
                }
            }
            else if (const auto *polygon = std::get_if<PolygonObstacle>(&obstacle))
            {
                std::vector<Triangle2> triangles;
                try
                {
                    triangles = triangulatePolygon(polygon->vertices);
                }
                catch (const std::invalid_argument &e)
                {
                    throw std::invalid_argument(obstacleLabel(index, "polygon") + e.what());
                }
                for (const auto &t : triangles)
                    add(prismOf(t));
            }
            else
            {
                const auto &grid = std::get<OccupancyGridObstacle>(obstacle);
                if (!std::isfinite(grid.resolution) || !(grid.resolution > 0.0) || !grid.origin.allFinite() ||
                    !std::isfinite(grid.yaw))
                    throw std::invalid_argument(obstacleLabel(index, "occupancy_grid") +
                                                "resolution must be finite and > 0, origin and yaw finite");
                std::vector<CellRectangle> rectangles;
                try
                {
                    rectangles = mergeOccupiedCells(grid);
                }
                catch (const std::invalid_argument &e)
                {
                    throw std::invalid_argument(obstacleLabel(index, "occupancy_grid") + e.what());
                }
                for (const auto &r : rectangles)
                {
                    add(boxOf(grid.gridToWorld(r.col, r.row), grid.gridToWorld(r.col + r.cols, r.row + r.rows),
                              grid.yaw));
                }
            }
        }

        /**
         * A query sphere at z = 0. One per thread, reused (allocating a shape and an object per query
         * cost ~10 % of planning), so that concurrent queries still share nothing mutable.
         */
        static Object &query(const Eigen::Vector2d &centre, double radius)
        {
            thread_local const auto sphere = std::make_shared<fcl::Sphered>(1.0);
            thread_local Object object(sphere);
            if (sphere->radius != radius)
            {
                sphere->radius = radius;
                sphere->computeLocalAABB();
            }
            object.setTranslation(Eigen::Vector3d(centre.x(), centre.y(), 0.0));
            object.computeAABB();
            return object;
        }

        bool collides(const Eigen::Vector2d &centre, double radius) const
        {
            if (objects.empty() || !boxes.mayCollide(centre, radius))
                return false;
            if (directSpheres)
                return hitsSphere(centre, radius);
            Object &q = query(centre, radius);
            fcl::DefaultCollisionData<double> data; // stops at the first contact
            manager.collide(&q, &data, fcl::DefaultCollisionFunction<double>);
            return data.result.isCollision();
        }

        double distance(const Eigen::Vector2d &centre, double radius) const
        {
            if (objects.empty())
                return std::numeric_limits<double>::infinity();
            Object &q = query(centre, radius);
            fcl::DefaultDistanceData<double> data;
            // Unsigned: FCL 0.7's penetration depth for convex pieces (EPA) can trip an internal assertion,
            // and the depth into one piece is not the depth into the union anyway. Overlap reports -1.
            data.request.enable_signed_distance = false;
            data.request.distance_tolerance = DISTANCE_TOLERANCE;
            manager.distance(&q, &data, fcl::DefaultDistanceFunction<double>);
            return std::max(0.0, data.result.min_distance);
        }
    };

    CollisionWorld::CollisionWorld(const Bounds &bounds, const std::vector<StaticObstacle> &obstacles,
                                   const CircleFootprint &footprint)
        : footprint_(footprint), bounds_(bounds), impl_(std::make_unique<Impl>())
    {
        validateBounds(bounds_);
        for (std::size_t i = 0; i < obstacles.size(); ++i)
            impl_->addObstacle(i, obstacles[i]);
        std::vector<Object *> raw;
        raw.reserve(impl_->objects.size());
        for (auto &object : impl_->objects)
            raw.push_back(object.get());
        impl_->manager.registerObjects(raw);
        impl_->manager.setup();
        impl_->boxes.build(impl_->objects);
        impl_->collectSpheres();
    }

    CollisionWorld::CollisionWorld(const Scenario &scenario)
        : CollisionWorld(scenario.bounds, scenario.staticObstacles,
                         CircleFootprint(scenario.vehicle.length, scenario.vehicle.width))
    {
    }

    CollisionWorld::~CollisionWorld() = default;
    CollisionWorld::CollisionWorld(CollisionWorld &&other) noexcept = default;
    CollisionWorld &CollisionWorld::operator=(CollisionWorld &&other) noexcept = default;

    std::size_t CollisionWorld::pieceCount() const
    {
        return impl_->objects.size();
    }

    double CollisionWorld::boundsDistance(const Pose2 &pose) const
    {
        return boundsDistance(Eigen::Vector2d(pose.x, pose.y),
                              Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta)));
    }

    double CollisionWorld::boundsDistance(const Eigen::Vector2d &centre, const Eigen::Vector2d &axis) const
    {
        // The corners as the scenario reader computes them (orientedRectangle), so that a start or goal it
        // accepts as touching an edge is not out by a rounding error here.
        const RectangleCorners corners = orientedRectangle(centre, axis, footprint_.length(), footprint_.width());
        double d = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d &q : corners)
            d = std::min({d, q.x() - bounds_.xmin, bounds_.xmax - q.x(), q.y() - bounds_.ymin, bounds_.ymax - q.y()});
        return d;
    }

    bool CollisionWorld::isCircleFree(const Circle &circle) const
    {
        return !impl_->collides(circle.centre, circle.radius);
    }

    double CollisionWorld::obstacleDistance(const Circle &circle) const
    {
        return impl_->distance(circle.centre, circle.radius);
    }

    bool CollisionWorld::poseValid(const Pose2 &pose, double radius, double boundsInflation) const
    {
        if (!isFinite(pose))
            return false;
        // One cos/sin per pose for the rectangle and all circles (this is the planner's innermost loop).
        const Eigen::Vector2d centre(pose.x, pose.y), axis(std::cos(pose.theta), std::sin(pose.theta));
        return boundsDistance(centre, axis) >= boundsInflation && circlesFree(centre, axis, radius);
    }

    bool CollisionWorld::circlesFree(const Eigen::Vector2d &centre, const Eigen::Vector2d &axis, double radius) const
    {
        for (double offset : footprint_.offsets())
            if (!isCircleFree(Circle{centre + offset * axis, radius}))
                return false;
        return true;
    }

    bool CollisionWorld::isValid(const Pose2 &pose) const
    {
        return poseValid(pose, footprint_.radius(), 0.0);
    }

    bool CollisionWorld::isValid(const Pose2 &pose, double inflation) const
    {
        if (!std::isfinite(inflation) || inflation < 0.0)
            throw std::invalid_argument("CollisionWorld::isValid: inflation must be finite and >= 0");
        return poseValid(pose, footprint_.radius() + inflation, inflation);
    }

    double CollisionWorld::clearance(const Pose2 &pose) const
    {
        if (!isFinite(pose))
            throw std::invalid_argument("CollisionWorld::clearance: pose is not finite");
        double best = boundsDistance(pose);
        for (int i = 0; i < footprint_.circleCount(); ++i)
            best = std::min(best, obstacleDistance(footprint_.circleAt(pose, i)));
        return best;
    }

    double CollisionWorld::motionCheckSpacing(double margin, double maxCurvature) const
    {
        if (!std::isfinite(margin) || !(margin > 0.0))
            throw std::invalid_argument("CollisionWorld::motionCheckSpacing: margin must be finite and > 0");
        if (!std::isfinite(maxCurvature) || maxCurvature < 0.0)
            throw std::invalid_argument("CollisionWorld::motionCheckSpacing: maxCurvature must be finite and >= 0");
        return 2.0 * margin / centreSpeedBound(maxCurvature);
    }

    double CollisionWorld::cornerSpeedBound(double maxCurvature) const
    {
        // A body point (a, b) (along, across the heading) moves at |(1 - b kappa) u + a kappa n| per unit
        // arc length of the reference point; over the rectangle this is largest at a corner.
        const double k = std::abs(maxCurvature);
        return std::hypot(1.0 + 0.5 * footprint_.width() * k, 0.5 * footprint_.length() * k);
    }

    double CollisionWorld::centreSpeedBound(double maxCurvature) const
    {
        return std::hypot(1.0, footprint_.maxAbsOffset() * std::abs(maxCurvature));
    }

    bool CollisionWorld::isMotionValid(const std::function<Pose2(double)> &poseAt, double length, double maxCurvature,
                                       double margin) const
    {
        const double spacing = motionCheckSpacing(margin, maxCurvature);
        if (!std::isfinite(length) || length < 0.0)
            throw std::invalid_argument("CollisionWorld::isMotionValid: length must be finite and >= 0");
        if (length / spacing > 1e8)
            throw std::invalid_argument("CollisionWorld::isMotionValid: length / spacing is too large");

        // A sample free with inflation r covers the arc length r / L on either side of it (L: the circles'
        // speed bound; its rectangle is kept r Lr / L inside the bounds, Lr: the corners' speed bound).
        // Open space is covered by a few samples free at a large inflation; only near obstacles does the
        // spacing fall to the margin's.
        const double centreSpeed = centreSpeedBound(maxCurvature);
        const double boundsPerInflation = cornerSpeedBound(maxCurvature) / centreSpeed;
        const double radius = footprint_.radius();
        struct Sample
        {
            double s;
            Pose2 pose;
            double cover; ///< arc length proven free on either side
        };
        std::vector<Sample> samples;
        samples.reserve(16);
        // The cover of a new sample at s, or -1 when it is not free at the margin (the motion is rejected).
        const auto sampleAt = [&](double s)
        {
            const Pose2 pose = poseAt(s);
            if (!isFinite(pose))
                return -1.0;
            // poseValid() at each inflation, the heading's cos/sin and the rectangle's bounds distance computed once.
            const Eigen::Vector2d centre(pose.x, pose.y), axis(std::cos(pose.theta), std::sin(pose.theta));
            const double inBounds = boundsDistance(centre, axis);
            const auto freeAt = [&](double r)
            { return inBounds >= r * boundsPerInflation && circlesFree(centre, axis, radius + r); };
            double inflation = margin;
            if (COVER_INFLATIONS[0] > margin && freeAt(COVER_INFLATIONS[0]))
                inflation = COVER_INFLATIONS[0];
            else if (!freeAt(margin))
                return -1.0;
            else if (COVER_INFLATIONS[1] > margin && freeAt(COVER_INFLATIONS[1]))
                inflation = COVER_INFLATIONS[1];
            samples.push_back({s, pose, inflation / centreSpeed});
            return samples.back().cover;
        };
        const double firstCover = sampleAt(0.0);
        if (firstCover < 0.0)
            return false;
        const double lastCover = sampleAt(length);
        if (lastCover < 0.0)
            return false;
        // Bisection order: far-apart samples first, so that a colliding motion is rejected early. An
        // interval is done once its end samples' covers meet; one shorter than 2 margin / L always is.
        struct Interval
        {
            double lo, hi, coverLo, coverHi;
        };
        std::vector<Interval> queue{{0.0, length, firstCover, lastCover}};
        for (std::size_t head = 0; head < queue.size(); ++head)
        {
            const Interval iv = queue[head];
            if (iv.coverLo + iv.coverHi >= iv.hi - iv.lo)
                continue;
            const double mid = 0.5 * (iv.lo + iv.hi);
            const double cover = sampleAt(mid);
            if (cover < 0.0)
                return false;
            queue.push_back({iv.lo, mid, iv.coverLo, cover});
            queue.push_back({mid, iv.hi, cover, iv.coverHi});
        }
        // The covers are exact only if s is arc length and |kappa| <= maxCurvature: catch gross misuse
        // (checked for accepted motions, where it matters) between consecutive samples.
        std::sort(samples.begin(), samples.end(), [](const Sample &a, const Sample &b) { return a.s < b.s; });
        const double slack = 1.0 + 1e-6;
        for (std::size_t i = 1; i < samples.size(); ++i)
        {
            const double ds = samples[i].s - samples[i - 1].s;
            const Pose2 &a = samples[i - 1].pose, &b = samples[i].pose;
            if (std::hypot(b.x - a.x, b.y - a.y) > ds * slack + 1e-9)
                throw std::invalid_argument("CollisionWorld::isMotionValid: the curve moves farther than its arc "
                                            "length between samples (is s the arc length?)");
            if (std::abs(angleDifference(b.theta, a.theta)) > maxCurvature * ds * slack + 1e-9)
                throw std::invalid_argument("CollisionWorld::isMotionValid: the curve turns faster than "
                                            "maxCurvature between samples");
        }
        return true;
    }
} // namespace lastmile
