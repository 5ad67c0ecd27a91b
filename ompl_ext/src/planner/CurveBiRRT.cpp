#include "lastmile/ompl_ext/planner/CurveBiRRT.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/goals/GoalLazySamples.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/planner/CurveLibraryCache.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        /** Connection candidates solved per new node: bounds the cost of an iteration. */
        constexpr int MAX_CONNECTION_ATTEMPTS = 8;
        /** Rough-condition factor: a curve of length about d turns by at most about kmax d. */
        constexpr double CLOSE_TURN_FACTOR = 0.7;
        /** Euclidean nearest nodes among which the forward-aware nearest node is chosen. */
        constexpr std::size_t NEAREST_CANDIDATES = 16;
        /** A two-step connection is tried only when its intermediate node scores below this, rad. */
        constexpr double TWO_STEP_MAX_SCORE = 0.3;
        /** Nearest nodes of the other tree that the two-curve connection modes are tried on. */
        constexpr std::size_t MAX_CONNECTION_CANDIDATES = 12;
        // Below these no pair of nodes is ever connectable (the planner could only time out), so they are
        // rejected like any out-of-range value; they are the lower ends of the declared range suggestions.
        constexpr double MIN_CONNECTION_RADIUS = 0.1;
        constexpr double MIN_CONNECTION_ANGLE = 0.05;
        /** Cell side of the trees' planar grid, in car lengths (1 m for the default car). */
        constexpr double NEIGHBOUR_CELL_FRACTION = 0.25;
        /** Curves tried per extension before the iteration gives up (the first is the paper's choice). */
        constexpr int EXTEND_ATTEMPTS = 3;
        /** A direct connection curve may be this many connection radii long (then it is split). */
        constexpr double LINK_LENGTH_FACTOR = 1.5;
        /** Table steps of a steering connection (the new node's tree grows towards the other node's pose). */
        constexpr int STEER_STEPS = 4;
        /** Other-tree nodes (Euclidean nearest) among which the steering connection picks its target. */
        constexpr std::size_t STEER_CANDIDATES = 8;
        /** Factor by which the sampling ellipse's semi-major axis grows when the trees stall. */
        constexpr double ELLIPSE_GROWTH_FACTOR = 1.25;
        /** Rejection tries to keep an ellipse sample inside the bounds and where the middle circle fits. */
        constexpr int MAX_SAMPLE_TRIES = 50;

        /** |(x, y)| without std::hypot's overflow care (slow; planar coordinates here never overflow). */
        inline double planarNorm(double x, double y)
        {
            return std::sqrt(x * x + y * y);
        }

        /** \brief \e text as an unsigned int: decimal digits only (surrounding blanks allowed), at most UINT_MAX. */
        unsigned int parseWholeNumber(const std::string &text, const std::string &what)
        {
            const std::size_t first = text.find_first_not_of(" \t");
            const std::size_t last = text.find_last_not_of(" \t");
            const std::string digits = first == std::string::npos ? "" : text.substr(first, last - first + 1);
            const bool digitsOnly =
                !digits.empty() && digits.size() <= 10 && digits.find_first_not_of("0123456789") == std::string::npos;
            const unsigned long long value = digitsOnly ? std::stoull(digits) : 0;
            if (!digitsOnly || value > std::numeric_limits<unsigned int>::max())
                throw std::invalid_argument("CurveBiRRT: " + what + " must be a whole number in [0, " +
                                            std::to_string(std::numeric_limits<unsigned int>::max()) + "], got \"" +
                                            text + "\"");
            return static_cast<unsigned int>(value);
        }

        void requireFinite(double v, double lo, double hi, const char *what)
        {
            if (!std::isfinite(v) || v < lo || v > hi)
                throw std::invalid_argument(std::string("CurveBiRRT: ") + what + " must be in [" + std::to_string(lo) +
                                            ", " + std::to_string(hi) + "], got " + std::to_string(v));
        }
    } // namespace

    CurveBiRRT::CurveBiRRT(const ob::SpaceInformationPtr &si)
        : ob::Planner(si, "CurveBiRRT"), treeDistance_(std::numeric_limits<double>::infinity())
    {
        specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
        specs_.directed = true;
        specs_.approximateSolutions = false;

        declareParam<double>("range", this, &CurveBiRRT::setRange, &CurveBiRRT::getRange, "0.:0.25:20.");
        declareParam<double>("tree_distance_threshold", this, &CurveBiRRT::setTreeDistanceThreshold,
                             &CurveBiRRT::getTreeDistanceThreshold, "0.:0.5:100.");
        declareParam<double>("gmm_probability", this, &CurveBiRRT::setMixtureProbability,
                             &CurveBiRRT::getMixtureProbability, "0.:0.05:1.");
        declareParam<double>("gmm_sigma", this, &CurveBiRRT::setMixtureSigma, &CurveBiRRT::getMixtureSigma,
                             "0.05:0.05:20.");
        declareParam<double>("eccentricity", this, &CurveBiRRT::setEccentricity, &CurveBiRRT::getEccentricity,
                             "0.05:0.05:0.95");
        declareParam<double>("connection_radius", this, &CurveBiRRT::setConnectionRadius,
                             &CurveBiRRT::getConnectionRadius, "0.1:0.1:20.");
        declareParam<double>("connection_max_angle", this, &CurveBiRRT::setConnectionMaxAngle,
                             &CurveBiRRT::getConnectionMaxAngle, "0.05:0.05:3.14");
        // Whole-number parameters are parsed here, not by OMPL's conversion, which wraps "-1" to 4294967295
        // and truncates "4.7" to 4 without a word: a value that is not a whole number in range is rejected.
        declareUnsignedParam("ellipse_growth_iterations", &CurveBiRRT::setEllipseGrowthIterations,
                             &CurveBiRRT::getEllipseGrowthIterations, "0:100:100000");
        declareUnsignedParam("gmm_stall_iterations", &CurveBiRRT::setMixtureStallIterations,
                             &CurveBiRRT::getMixtureStallIterations, "0:100:10000");
        declareParam<double>("duplicate_distance", this, &CurveBiRRT::setDuplicateDistance,
                             &CurveBiRRT::getDuplicateDistance, "0.:0.05:2.");
        declareParam<double>("duplicate_angle", this, &CurveBiRRT::setDuplicateAngle, &CurveBiRRT::getDuplicateAngle,
                             "0.01:0.01:1.");
        declareParam<std::string>("sampling", this, &CurveBiRRT::setSampling, &CurveBiRRT::getSampling, "gmm,random");
        declareParam<std::string>("table_file", this, &CurveBiRRT::setTableFile, &CurveBiRRT::getTableFile);
        declareUnsignedParam("seed", &CurveBiRRT::setSeed, &CurveBiRRT::getSeed, "0:1:4294967295");

        addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterationCount()); });
        addPlannerProgressProperty("nodes INTEGER", [this] { return std::to_string(nodeCount()); });
        addPlannerProgressProperty("tree distance REAL", [this] { return ompl::toString(treeDistance()); });
    }

    void CurveBiRRT::declareUnsignedParam(const std::string &name, void (CurveBiRRT::*setter)(unsigned int),
                                          unsigned int (CurveBiRRT::*getter)() const, const std::string &range)
    {
        params().declareParam<std::string>(
            name, [this, name, setter](const std::string &text) { (this->*setter)(parseWholeNumber(text, name)); },
            [this, getter] { return std::to_string((this->*getter)()); });
        params()[name].setRangeSuggestion(range);
    }

    CurveBiRRT::~CurveBiRRT()
    {
        freeMemory();
    }

    void CurveBiRRT::setRange(double range)
    {
        requireFinite(range, 0.0, 1e6, "range");
        range_ = range;
    }

    void CurveBiRRT::setTreeDistanceThreshold(double d)
    {
        requireFinite(d, 0.0, 1e9, "tree_distance_threshold");
        treeDistanceThreshold_ = d;
    }

    void CurveBiRRT::setMixtureProbability(double p)
    {
        requireFinite(p, 0.0, 1.0, "gmm_probability");
        mixtureProbability_ = p;
    }

    void CurveBiRRT::setMixtureSigma(double sigma)
    {
        requireFinite(sigma, 1e-6, 1e6, "gmm_sigma");
        mixtureSigma_ = sigma;
        mixture_.reset(); // rebuilt by the next solve
        mixtureDirty_ = true;
    }

    void CurveBiRRT::setEccentricity(double e)
    {
        if (!(e > 0.0 && e < 1.0))
            throw std::invalid_argument("CurveBiRRT: eccentricity must be in (0, 1), got " + std::to_string(e));
        eccentricity_ = e;
        ellipse_.reset(); // rebuilt (unit growth) by the next solve: a change takes effect without clear()
    }

    void CurveBiRRT::setEllipseGrowthIterations(unsigned int iterations)
    {
        ellipseGrowthIterations_ = iterations;
    }

    void CurveBiRRT::setMixtureStallIterations(unsigned int iterations)
    {
        mixtureStallIterations_ = iterations;
    }

    double CurveBiRRT::effectiveMixtureProbability() const
    {
        if (mixtureStallIterations_ == 0)
            return mixtureProbability_;
        const unsigned long stalls = (iterations_.load() - lastApproach_) / mixtureStallIterations_;
        return std::ldexp(mixtureProbability_, -static_cast<int>(std::min(stalls, 64UL)));
    }

    void CurveBiRRT::setConnectionRadius(double r)
    {
        requireFinite(r, MIN_CONNECTION_RADIUS, 1e6, "connection_radius");
        connectionRadius_ = r;
    }

    void CurveBiRRT::setConnectionMaxAngle(double a)
    {
        requireFinite(a, MIN_CONNECTION_ANGLE, M_PI, "connection_max_angle");
        connectionMaxAngle_ = a;
    }

    void CurveBiRRT::setDuplicateDistance(double d)
    {
        requireFinite(d, 0.0, 1e6, "duplicate_distance");
        duplicateDistance_ = d;
    }

    void CurveBiRRT::setDuplicateAngle(double a)
    {
        if (!(a > 0.0 && a <= M_PI))
            throw std::invalid_argument("CurveBiRRT: duplicate_angle must be in (0, pi], got " + std::to_string(a));
        duplicateAngle_ = a;
    }

    void CurveBiRRT::setSampling(const std::string &mode)
    {
        if (mode == "gmm")
            useMixture_ = true;
        else if (mode == "random")
            useMixture_ = false;
        else
            throw std::invalid_argument("CurveBiRRT: sampling must be \"gmm\" or \"random\", got \"" + mode + "\"");
    }

    void CurveBiRRT::setTableFile(const std::string &file)
    {
        if (file != tableFile_)
            library_.reset(); // reloaded by the next setup()
        tableFile_ = file;
        setup_ = false;
    }

    void CurveBiRRT::setSeed(unsigned int seed)
    {
        seed_ = seed;
        if (seed_ != 0)
            rng_.setLocalSeed(seed_);
    }

    void CurveBiRRT::setCurveLibrary(std::shared_ptr<const CurveLibrary> library)
    {
        library_ = std::move(library);
    }

    void CurveBiRRT::setup()
    {
        ob::Planner::setup();
        space_ = dynamic_cast<const CurvatureStateSpace *>(si_->getStateSpace().get());
        if (!space_)
            throw ompl::Exception(getName(), "needs a lastmile::CurvatureStateSpace");
        // A motion validator of the user's own is kept and asked for every edge too (after the curve checks),
        // so that the returned path passes PathGeometric::check() with it.
        validator_ = curveMotionValidatorFor(si_, userMotionValidator_);
        if (userMotionValidator_)
        {
            OMPL_INFORM("%s: the motion validator is not a CurveMotionValidator: edges are checked along their "
                        "curves and then with it",
                        getName().c_str());
        }
        const VehicleParams &v = space_->vehicle();
        if (!library_)
        {
            try
            {
                library_ = sharedCurveLibrary(v, tableFile_);
            }
            catch (const std::exception &e) // an application that plans with OMPL catches ompl::Exception
            {
                throw ompl::Exception(getName(), std::string("table_file: ") + e.what());
            }
        }
        const VehicleParams &lv = library_->vehicle();
        if (lv.length != v.length || lv.maxCurvature != v.maxCurvature || lv.maxCurvatureRate != v.maxCurvatureRate)
            throw ompl::Exception(getName(), "the curve library was made for another vehicle");
        entryEndCos_.resize(library_->size());
        entryEndSin_.resize(library_->size());
        for (std::size_t i = 0; i < library_->size(); ++i)
        {
            entryEndCos_[i] = std::cos(library_->entry(i).dtheta);
            entryEndSin_[i] = std::sin(library_->entry(i).dtheta);
        }
        // The trees' distance is motionDistance(), the Euclidean one of the node positions: a planar grid
        // answers exactly as GNAT did (ties aside: in creation order now), at a fraction of the cost.
        const auto position = [](Motion *const &m) { return std::make_pair(m->node.pose.x, m->node.pose.y); };
        const double cell = std::max(0.1, NEIGHBOUR_CELL_FRACTION * v.length);
        if (!tStart_)
            tStart_ = std::make_shared<PlanarGridNearestNeighbors<Motion *>>(cell, position);
        if (!tGoal_)
            tGoal_ = std::make_shared<PlanarGridNearestNeighbors<Motion *>>(cell, position);
    }

    double CurveBiRRT::motionDistance(const Motion *a, const Motion *b) const
    {
        // Euclidean in the plane (what the trees' planar grid computes), cheap; heading is handled by extend/connect.
        return planarNorm(a->node.pose.x - b->node.pose.x, a->node.pose.y - b->node.pose.y);
    }

    void CurveBiRRT::freeMemory()
    {
        std::vector<Motion *> motions;
        for (Tree *t : {&tStart_, &tGoal_})
        {
            if (!*t)
                continue;
            motions.clear();
            (*t)->list(motions);
            for (Motion *m : motions)
            {
                if (m->state)
                    si_->freeState(m->state);
                delete m;
            }
        }
    }

    void CurveBiRRT::clear()
    {
        ob::Planner::clear();
        freeMemory();
        if (tStart_)
            tStart_->clear();
        if (tGoal_)
            tGoal_->clear();
        samples_.clear();
        sampleCount_ = 0;
        sampleStride_ = 1;
        solution_.clear();
        closestStart_ = closestGoal_ = nullptr;
        links_.clear();
        mixtureDirty_ = true;
        mixtureCentres_.clear();
        ellipse_.reset();
        mixture_.reset();
        iterations_ = 0;
        lastApproach_ = 0;
        nodes_ = 0;
        motionsCreated_ = 0;
        treeDistance_ = std::numeric_limits<double>::infinity();
        if (seed_ != 0)
            rng_.setLocalSeed(seed_);
    }

    CurveBiRRT::Motion *CurveBiRRT::newMotion()
    {
        auto *m = new Motion();
        m->id = motionsCreated_++;
        return m;
    }

    std::vector<CurveBiRRT::Motion *> CurveBiRRT::motionsInCreationOrder(const Tree &tree)
    {
        std::vector<Motion *> motions;
        if (tree)
            tree->list(motions);
        std::sort(motions.begin(), motions.end(), [](const Motion *a, const Motion *b) { return a->id < b->id; });
        return motions;
    }

    CurveBiRRT::Motion *CurveBiRRT::addRoot(Tree &tree, const ob::State *state, int tag)
    {
        auto *m = newMotion();
        m->state = si_->cloneState(state);
        m->node = CurvatureStateSpace::toNode(state);
        m->node.pose.theta = normalizeAngle(m->node.pose.theta);
        m->tag = tag;
        tree->add(m);
        ++nodes_;
        return m;
    }

    Eigen::Vector2d CurveBiRRT::drawSample()
    {
        Sample s;
        const bool close = useMixture_ && closestStart_ && treeDistance_.load() < treeDistanceThreshold_;
        if (close && rng_.uniform01() < effectiveMixtureProbability())
        {
            if (mixtureDirty_)
                rebuildMixtureCentres();
            s.point = mixture_->sample(rng_);
            s.fromMixture = true;
        }
        else
        {
            const ob::RealVectorBounds &b = space_->getBounds();
            const CollisionWorld *world = validator_->world();
            for (int i = 0; i < MAX_SAMPLE_TRIES; ++i)
            {
                s.point = ellipse_->sample(rng_);
                if (s.point.x() < b.low[0] || s.point.x() > b.high[0] || s.point.y() < b.low[1] ||
                    s.point.y() > b.high[1])
                    continue;
                // A point where not even the car's middle circle fits is no place to grow towards: in a
                // corridor or a parking lot most of the ellipse is wall.
                if (!world || world->isCircleFree(Circle{s.point, world->footprint().radius()}))
                    break;
            }
        }
        keepSample(s);
        return s.point;
    }

    void CurveBiRRT::keepSample(const Sample &s)
    {
        if (sampleCount_++ % sampleStride_ != 0)
            return;
        samples_.push_back(s);
        if (samples_.size() < MAX_KEPT_SAMPLES)
            return;
        // Keep every other one: the kept samples are then those drawn at multiples of the doubled stride.
        std::deque<Sample> thinned;
        for (std::size_t k = 0; k < samples_.size(); k += 2)
            thinned.push_back(samples_[k]);
        samples_.swap(thinned);
        sampleStride_ *= 2;
    }

    void CurveBiRRT::growEllipse()
    {
        // The ellipse is a guess of where the path lies, not an informed set (no path is known yet): when
        // the trees stall inside it (a U-turn wider than the ellipse, a way round outside it), it grows
        // until it covers the whole bounds, which keeps the sampling complete.
        const ob::RealVectorBounds &b = space_->getBounds();
        const double diagonal = std::hypot(b.high[0] - b.low[0], b.high[1] - b.low[1]);
        if (ellipse_->semiMinor() >= diagonal)
            return;
        ellipse_ = std::make_unique<EllipseSampler>(ellipseFoci_[0], ellipseFoci_[1], eccentricity_,
                                                    ELLIPSE_GROWTH_FACTOR * ellipse_->semiMajor());
    }

    void CurveBiRRT::rebuildMixtureCentres()
    {
        // The potentially shortest path: start root -> ... -> closest start-tree node, then the closest
        // goal-tree node -> ... -> goal root.
        std::vector<Eigen::Vector2d> centres;
        for (const Motion *m = closestStart_; m; m = m->parent)
            centres.emplace_back(m->node.pose.x, m->node.pose.y);
        std::reverse(centres.begin(), centres.end());
        for (const Motion *m = closestGoal_; m; m = m->parent)
            centres.emplace_back(m->node.pose.x, m->node.pose.y);
        mixture_->setCentres(std::move(centres));
        mixtureDirty_ = false;
    }

    CurveBiRRT::Motion *CurveBiRRT::extend(Motion *near, const Eigen::Vector2d &target)
    {
        const CurveLibrary &lib = *library_;
        const bool goalSide = near->tag == GOAL_TREE_TAG;
        // The goal tree drives backwards into its nodes: extend the flipped node, flip the result back.
        const PathNode frame = goalSide ? flipped(near->node) : near->node;
        const Pose2 rel = relativePose(frame.pose, Pose2{target.x(), target.y(), 0.0});
        const double rMax = range_ > 0.0 ? std::min(range_, lib.config().maxRadius) : lib.config().maxRadius;
        const double r =
            std::clamp(planarNorm(rel.x, rel.y), lib.config().minRadius, std::max(lib.config().minRadius, rMax));
        const double beta = std::atan2(rel.y, rel.x);
        const int level = lib.nearestCurvatureLevel(frame.kappa);
        const bool onGrid = lib.exactCurvatureLevel(frame.kappa) >= 0;
        const CurveEntryRange cell = lib.lookup(level, r, beta);

        // The paper's choice first: among the cell's unused curves, the one whose end heading points
        // most directly at the sample. When it collides, a short step in the same direction (the
        // innermost ring), then the unused curve of the node's level ending nearest the clamped target:
        // a node next to an obstacle still grows, and keeps growing until all its curves are tried.
        const Eigen::Vector2d aim = Eigen::Vector2d(rel.x, rel.y).normalized() * r;
        for (int attempt = 0; attempt < EXTEND_ATTEMPTS; ++attempt)
        {
            std::size_t best = lib.size();
            if (attempt == 0)
                best = bestCellEntry(near, cell, rel);
            else if (attempt == 1)
                best = bestCellEntry(near, lib.lookup(level, lib.config().minRadius, beta), rel);
            if (best == lib.size())
                best = nearestLevelEntry(near, level, aim);
            if (best == lib.size())
            {
                near->exhausted = true;
                return nullptr;
            }
            markUsed(near, best);
            const CurveEntry &e = lib.entry(best);
            CubicCurvatureCurve curve = e.curve();
            if (!onGrid)
            {
                // Off-grid curvature (e.g. the start's): solve online from it to the entry's end state.
                const CurveSolverResult res = space_->solver().solve(frame.kappa, e.kappaF, e.dx, e.dy, e.dtheta);
                if (!res.feasible() || !(res.curve.length() < lib.config().maxLength))
                    continue;
                curve = res.curve;
            }
            PathNode end = curveEnd(frame, curve);
            end.kappa = e.kappaF; // exactly the level, so the next table lookup is on the grid
            end.s = 0.0;
            if (isDuplicate(near, end))
                continue;
            if (Motion *child = makeChild(near, curve, end))
                return child;
        }
        return nullptr;
    }

    std::size_t CurveBiRRT::bestCellEntry(const Motion *near, const CurveEntryRange &cell, const Pose2 &rel) const
    {
        const CurveLibrary &lib = *library_;
        const double kmax = space_->vehicle().maxCurvature;
        std::size_t best = lib.size();
        double bestScore = std::numeric_limits<double>::infinity();
        for (std::size_t i = cell.begin; i < cell.end; ++i)
        {
            if (isUsed(near, i))
                continue;
            const CurveEntry &e = lib.entry(i);
            const double dir = std::atan2(rel.y - e.dy, rel.x - e.dx);
            // Tie-break towards ending straighter: such nodes extend in more directions.
            const double score = std::abs(normalizeAngle(dir - e.dtheta)) + 1e-3 * std::abs(e.kappaF) / kmax;
            if (score < bestScore)
            {
                bestScore = score;
                best = i;
            }
        }
        return best;
    }

    std::size_t CurveBiRRT::nearestLevelEntry(const Motion *near, int level, const Eigen::Vector2d &aim) const
    {
        const CurveLibrary &lib = *library_;
        const CurveEntryRange all = lib.levelEntries(level);
        std::size_t best = lib.size();
        double bestDistance = std::numeric_limits<double>::infinity();
        for (std::size_t i = all.begin; i < all.end; ++i)
        {
            if (isUsed(near, i))
                continue;
            const CurveEntry &e = lib.entry(i);
            const double d = planarNorm(e.dx - aim.x(), e.dy - aim.y());
            if (d < bestDistance)
            {
                bestDistance = d;
                best = i;
            }
        }
        return best;
    }

    Pose2 CurveBiRRT::relativeToEntryEnd(std::size_t entry, const Pose2 &target) const
    {
        // relativePose(end pose of the entry, target) with the end heading's cos/sin cached (hot loops).
        const CurveEntry &e = library_->entry(entry);
        const double c = entryEndCos_[entry], s = entryEndSin_[entry];
        const double dx = target.x - e.dx, dy = target.y - e.dy;
        return {c * dx + s * dy, -s * dx + c * dy, angleDifference(target.theta, e.dtheta)};
    }

    bool CurveBiRRT::isUsed(const Motion *m, std::size_t entry)
    {
        const std::size_t word = entry / 64;
        return word < m->usedEntries.size() && ((m->usedEntries[word] >> (entry % 64)) & 1U) != 0;
    }

    void CurveBiRRT::markUsed(Motion *m, std::size_t entry) const
    {
        if (m->usedEntries.empty())
            m->usedEntries.assign((library_->size() + 63) / 64, 0);
        m->usedEntries[entry / 64] |= std::uint64_t{1} << (entry % 64);
    }

    CurveBiRRT::Motion *CurveBiRRT::makeChild(Motion *parent, const CubicCurvatureCurve &curve, const PathNode &end)
    {
        const bool goalSide = parent->tag == GOAL_TREE_TAG;
        auto *m = newMotion();
        m->tag = parent->tag;
        m->parent = parent;
        if (goalSide)
        {
            m->node = flipped(end);
            m->curve = curve.reversed();
        }
        else
        {
            m->node = end;
            m->curve = curve;
        }
        const PathNode &edgeStart = goalSide ? m->node : parent->node;
        m->state = si_->allocState();
        CurvatureStateSpace::fromNode(m->node, m->state);
        if (!si_->isValid(m->state) || !validator_->checkEdge(edgeStart, m->curve) ||
            !userAcceptsEdge(goalSide ? m : parent, goalSide ? parent : m))
        {
            si_->freeState(m->state);
            delete m;
            return nullptr;
        }
        return m;
    }

    bool CurveBiRRT::isDuplicate(const Motion *parent, const PathNode &end)
    {
        if (!(duplicateDistance_ > 0.0))
            return false;
        // A boxed-in tree otherwise piles up near-copies of its frontier (one parent's cell curves end at the
        // same point with slightly different headings), each of which is then extended and exhausted in turn;
        // without them its nodes, and the iterations that "grow the smaller tree" gives it, go elsewhere.
        const bool goalSide = parent->tag == GOAL_TREE_TAG;
        const PathNode node = goalSide ? flipped(end) : end;
        query_.node.pose = node.pose;
        bool found = false;
        std::vector<Motion *> none; // the filter answers every node false: only whether one matched is needed
        (goalSide ? tGoal_ : tStart_)
            ->nearestR(&query_, duplicateDistance_, none,
                       [&](const Motion *o)
                       {
                           found = found ||
                                   (std::abs(angleDifference(o->node.pose.theta, node.pose.theta)) < duplicateAngle_ &&
                                    std::abs(o->node.kappa - node.kappa) < 1e-9);
                           return false;
                       });
        return found;
    }

    bool CurveBiRRT::userAcceptsEdge(const Motion *from, const Motion *to) const
    {
        return !userMotionValidator_ || userMotionValidator_->checkMotion(from->state, to->state);
    }

    CurveBiRRT::Motion *CurveBiRRT::nearestForward(Tree &tree, const Eigen::Vector2d &target)
    {
        query_.node.pose = Pose2{target.x(), target.y(), 0.0};
        // A forward-only car reaches what lies ahead: distance plus the turn towards the target at the
        // minimum turning radius (in the node's driving frame: flipped for the goal tree). Nodes whose
        // curves are all tried are skipped; the candidate set widens until one is found.
        const double turnRadius = 1.0 / space_->vehicle().maxCurvature;
        std::vector<Motion *> nbrs;
        for (std::size_t k = NEAREST_CANDIDATES;; k *= 4)
        {
            tree->nearestK(&query_, k, nbrs);
            Motion *best = nullptr;
            double bestCost = std::numeric_limits<double>::infinity();
            for (Motion *m : nbrs)
            {
                if (m->exhausted)
                    continue;
                const PathNode frame = m->tag == GOAL_TREE_TAG ? flipped(m->node) : m->node;
                const Pose2 rel = relativePose(frame.pose, query_.node.pose);
                const double cost = planarNorm(rel.x, rel.y) + turnRadius * std::abs(std::atan2(rel.y, rel.x));
                if (cost < bestCost)
                {
                    bestCost = cost;
                    best = m;
                }
            }
            if (best || nbrs.size() < k)
                return best;
        }
    }

    void CurveBiRRT::updateClosestPair(Motion *m, Tree &other)
    {
        if (other->size() == 0)
            return;
        Motion *o = other->nearest(m);
        const double d = motionDistance(m, o);
        if (d < treeDistance_.load())
        {
            treeDistance_ = d;
            lastApproach_ = iterations_.load();
            closestStart_ = m->tag == START_TREE_TAG ? m : o;
            closestGoal_ = m->tag == START_TREE_TAG ? o : m;
            mixtureDirty_ = true;
        }
    }

    bool CurveBiRRT::turnAllowsLink(double dtheta, double dkappa, double maxLength) const
    {
        const VehicleParams &v = space_->vehicle();
        return dtheta <= connectionMaxAngle_ && dtheta <= v.maxCurvature * maxLength &&
               dkappa <= v.maxCurvatureRate * maxLength;
    }

    bool CurveBiRRT::solveLink(const PathNode &from, const PathNode &to, double maxLength, CubicCurvatureCurve &curve,
                               int *solves) const
    {
        const VehicleParams &v = space_->vehicle();
        // Rough conditions (necessary ones only): the target ahead, a heading change and a bearing that
        // a curve at most maxLength long can turn through, and a curvature change the rate limit allows.
        // Close pairs are only connectable when nearly aligned: |dtheta| and |bearing| scale with d.
        // The tests that need no rotation come first (most pairs a dense tree offers fail them, and the
        // frame's sincos was a tenth of the planner's time); the bearing's limit is tested last, and
        // without atan2 for a target abeam or behind (same decisions in any order: no side effects).
        const double dtheta = std::abs(angleDifference(to.pose.theta, from.pose.theta));
        if (!turnAllowsLink(dtheta, std::abs(to.kappa - from.kappa), maxLength))
            return false;
        const Pose2 rel = relativePose(from.pose, to.pose);
        const double d = planarNorm(rel.x, rel.y);
        if (!(d > 1e-6) || d >= maxLength || dtheta > CLOSE_TURN_FACTOR * v.maxCurvature * d)
            return false;
        const double bearingLimit =
            std::min({connectionMaxAngle_, v.maxCurvature * maxLength, CLOSE_TURN_FACTOR * v.maxCurvature * d});
        if (rel.x <= 0.0 && bearingLimit < 0.5 * M_PI) // |atan2(y, x)| >= pi/2 for x <= 0
            return false;
        if (std::abs(std::atan2(rel.y, rel.x)) > bearingLimit)
            return false;
        if (solves)
            ++*solves;
        const CurveSolverResult res = space_->connect(from, to);
        if (!res.feasible() || !(res.curve.length() < maxLength))
            return false;
        curve = res.curve;
        return true;
    }

    bool CurveBiRRT::connect(Motion *m, Tree &other)
    {
        if (other->size() == 0)
            return false;
        const CurveLibrary &lib = *library_;
        const VehicleParams &v = space_->vehicle();
        const bool goalSide = m->tag == GOAL_TREE_TAG;
        // Work in m's driving frame: flipped for the goal tree, where a curve from flipped(m) to
        // flipped(o) is, reversed, the forward connection from o to m.
        const auto frameOf = [goalSide](const Motion *x) { return goalSide ? flipped(x->node) : x->node; };
        const PathNode X = frameOf(m);
        // Candidates, sorted by distance: the MAX_CONNECTION_CANDIDATES nearest within the two-step reach
        // (all modes), then every node within connectionRadius_ (direct links only). Two queries, not one
        // over the two-step radius, which in a dense tree returns thousands of nodes that are never tried.
        const double twoStepRadius = connectionRadius_ + lib.config().maxRadius;
        std::vector<Motion *> nbrs;
        other->nearestK(m, MAX_CONNECTION_CANDIDATES, nbrs);
        while (!nbrs.empty() && motionDistance(m, nbrs.back()) > twoStepRadius)
            nbrs.pop_back();
        if (nbrs.size() == MAX_CONNECTION_CANDIDATES && motionDistance(m, nbrs.back()) <= connectionRadius_)
        {
            // Beyond the nearest ones only direct links are tried, and solveLink() rejects a pair whose
            // turn cannot be linked before anything else (and before counting a solve): such nodes are
            // left out of the query before it sorts (same candidates in the same order otherwise; in a dense
            // tree most of the thousands within the radius face the wrong way).
            const double maxLength = maxLinkLength();
            std::vector<Motion *> rest;
            other->nearestR(
                m, connectionRadius_, rest,
                [&](const Motion *o)
                {
                    const double theta = goalSide ? normalizeAngle(o->node.pose.theta + M_PI) : o->node.pose.theta;
                    const double dkappa = std::abs((goalSide ? -o->node.kappa : o->node.kappa) - X.kappa);
                    return turnAllowsLink(std::abs(angleDifference(theta, X.pose.theta)), dkappa, maxLength) &&
                           std::find(nbrs.begin(), nbrs.end(), o) == nbrs.end();
                });
            nbrs.insert(nbrs.end(), rest.begin(), rest.end());
        }
        const bool onGrid = lib.exactCurvatureLevel(X.kappa) >= 0;
        int solves = 0;
        CubicCurvatureCurve link;
        for (std::size_t k = 0; k < nbrs.size(); ++k)
        {
            Motion *o = nbrs[k];
            if (solves >= MAX_CONNECTION_ATTEMPTS)
                break;
            const PathNode Y = frameOf(o);
            const double d = motionDistance(m, o);
            // Direct: one curve from m to o.
            if (d <= connectionRadius_)
            {
                if (solveLink(X, Y, maxLinkLength(), link, &solves) && finishLink(m, o, link))
                    return true;
            }
            // The two-curve modes cost far more than a direct try: only for the nearest candidates.
            if (k >= MAX_CONNECTION_CANDIDATES)
                continue;
            if (connectViaMidState(m, o, X, Y))
                return true;
            // Two steps: a table curve from m whose end is well placed for a curve to o.
            if (!onGrid)
                continue;
            const Pose2 relY = relativePose(X.pose, Y.pose);
            const double bearing = std::atan2(relY.y, relY.x);
            if (std::abs(bearing) > connectionMaxAngle_)
                continue;
            const int level = lib.nearestCurvatureLevel(X.kappa);
            std::size_t best = lib.size();
            double bestScore = TWO_STEP_MAX_SCORE;
            for (int ri = 0; ri < lib.config().radiusCount; ++ri)
            {
                if (lib.radius(ri) >= d)
                    break;
                const CurveEntryRange cell = lib.lookup(level, lib.radius(ri), bearing);
                for (std::size_t i = cell.begin; i < cell.end; ++i)
                {
                    if (isUsed(m, i))
                        continue;
                    const CurveEntry &e = lib.entry(i);
                    const Pose2 rel = relativeToEntryEnd(i, relY);
                    const double dE = planarNorm(rel.x, rel.y);
                    if (dE < lib.config().minRadius || dE > connectionRadius_)
                        continue;
                    const double bE = std::atan2(rel.y, rel.x);
                    // How far the heading change differs from the natural one of a curve through both.
                    const double score =
                        std::abs(CurveLibrary::naturalHeading(e.kappaF, Y.kappa, dE, bE) - normalizeAngle(rel.theta)) +
                        0.5 * std::abs(bE);
                    if (score < bestScore)
                    {
                        bestScore = score;
                        best = i;
                    }
                }
            }
            if (best == lib.size())
                continue;
            markUsed(m, best);
            const CurveEntry &e = lib.entry(best);
            PathNode E = curveEnd(X, e.curve());
            E.kappa = e.kappaF;
            E.s = 0.0;
            ++solves;
            if (!solveLink(E, Y, v.length, link))
                continue;
            Motion *mid = makeChild(m, e.curve(), E);
            if (!mid)
                continue;
            Tree &own = goalSide ? tGoal_ : tStart_;
            own->add(mid);
            ++nodes_;
            if (finishLink(mid, o, link))
                return true;
        }
        return false;
    }

    bool CurveBiRRT::connectViaMidState(Motion *m, Motion *o, const PathNode &X, const PathNode &Y)
    {
        // Two curves X -> M -> Y through a free intermediate state M near the chord's middle: each half
        // needs half the turning, which makes far more pairs connectable than one curve.
        const VehicleParams &v = space_->vehicle();
        const Pose2 rel = relativePose(X.pose, Y.pose);
        const double d = planarNorm(rel.x, rel.y);
        if (d < 1.0 || d >= 2.0 * v.length * 0.95)
            return false;
        const double bearing = std::atan2(rel.y, rel.x);
        const double dth = normalizeAngle(rel.theta);
        if (std::abs(bearing) > connectionMaxAngle_ || std::abs(dth) > connectionMaxAngle_)
            return false;
        const double chordHeading = bearing;
        // Mid heading candidates: chord direction, pushed away from the mean end heading (S-curves).
        const double meanEnd = 0.5 * dth;
        const double candidates[] = {chordHeading, chordHeading + 0.5 * (chordHeading - meanEnd),
                                     0.5 * (chordHeading + meanEnd), chordHeading + (chordHeading - meanEnd)};
        const double kmid[] = {0.0, 0.5 * (X.kappa + Y.kappa)};
        CubicCurvatureCurve c1, c2;
        for (double h : candidates)
            for (double km : kmid)
            {
                PathNode M;
                M.pose = compose(X.pose, Pose2{0.5 * rel.x, 0.5 * rel.y, h});
                M.kappa = km;
                if (!solveLink(X, M, v.length, c1))
                    continue;
                if (!solveLink(M, Y, v.length, c2))
                    continue;
                // M joins m's tree; then the second curve is the link.
                Motion *mid = makeChild(m, c1, M);
                if (!mid)
                    continue;
                Tree &own = m->tag == GOAL_TREE_TAG ? tGoal_ : tStart_;
                own->add(mid);
                ++nodes_;
                return finishLink(mid, o, c2);
            }
        return false;
    }

    std::size_t CurveBiRRT::steerEntry(const Motion *c, const PathNode &from, const PathNode &to) const
    {
        // The unused table curve from c whose end sees \e to best for a direct curve: near, ahead, and
        // with the heading change a curve through both would naturally have (pose distance in c's frame).
        const CurveLibrary &lib = *library_;
        const double turnRadius = 1.0 / space_->vehicle().maxCurvature;
        const CurveEntryRange all = lib.levelEntries(lib.nearestCurvatureLevel(from.kappa));
        const Pose2 relTo = relativePose(from.pose, to.pose);
        std::size_t best = lib.size();
        double bestScore = std::numeric_limits<double>::infinity();
        for (std::size_t i = all.begin; i < all.end; ++i)
        {
            if (isUsed(c, i))
                continue;
            const CurveEntry &e = lib.entry(i);
            const Pose2 rel = relativeToEntryEnd(i, relTo);
            const double d = planarNorm(rel.x, rel.y);
            const double b = std::atan2(rel.y, rel.x);
            const double turn =
                d > 1e-6 ? std::abs(CurveLibrary::naturalHeading(e.kappaF, to.kappa, d, b) - normalizeAngle(rel.theta))
                         : std::abs(normalizeAngle(rel.theta));
            const double score = d + turnRadius * (std::abs(b) + turn);
            if (score < bestScore)
            {
                bestScore = score;
                best = i;
            }
        }
        return best;
    }

    bool CurveBiRRT::steerConnect(Motion *m, Tree &other)
    {
        // RRT-Connect's "connect" for a car: trees that meet with incompatible headings have no direct
        // curve between their nearby nodes; grow m's tree a few table steps towards the pose of the
        // best-placed nearby node of the other tree, trying the direct link after each step.
        if (other->size() == 0 || library_->exactCurvatureLevel(m->node.kappa) < 0)
            return false;
        const bool goalSide = m->tag == GOAL_TREE_TAG;
        const auto frameOf = [goalSide](const Motion *x) { return goalSide ? flipped(x->node) : x->node; };
        const double turnRadius = 1.0 / space_->vehicle().maxCurvature;
        std::vector<Motion *> nbrs;
        other->nearestK(m, STEER_CANDIDATES, nbrs);
        const PathNode X = frameOf(m);
        Motion *o = nullptr;
        double bestCost = std::numeric_limits<double>::infinity();
        for (Motion *cand : nbrs)
        {
            const Pose2 rel = relativePose(X.pose, frameOf(cand).pose);
            const double cost = planarNorm(rel.x, rel.y) +
                                turnRadius * (std::abs(std::atan2(rel.y, rel.x)) + std::abs(normalizeAngle(rel.theta)));
            if (cost < bestCost)
            {
                bestCost = cost;
                o = cand;
            }
        }
        if (!o)
            return false;
        // (Steering the other tree's node towards m as well was measured: no better, slower.)
        return steerTowards(m, o);
    }

    bool CurveBiRRT::steerTowards(Motion *m, Motion *o)
    {
        const bool goalSide = m->tag == GOAL_TREE_TAG;
        const auto frameOf = [goalSide](const Motion *x) { return goalSide ? flipped(x->node) : x->node; };
        const PathNode Y = frameOf(o);
        Tree &own = goalSide ? tGoal_ : tStart_;
        Tree &other = goalSide ? tStart_ : tGoal_;
        Motion *c = m;
        CubicCurvatureCurve link;
        for (int step = 0; step < STEER_STEPS; ++step)
        {
            const PathNode from = frameOf(c);
            const std::size_t best = steerEntry(c, from, Y);
            if (best == library_->size())
                return false;
            markUsed(c, best);
            const CurveEntry &e = library_->entry(best);
            PathNode end = curveEnd(from, e.curve());
            end.kappa = e.kappaF;
            end.s = 0.0;
            if (isDuplicate(c, end))
                return false;
            Motion *child = makeChild(c, e.curve(), end);
            if (!child)
                return false;
            own->add(child);
            ++nodes_;
            updateClosestPair(child, other);
            c = child;
            if (solveLink(end, Y, maxLinkLength(), link) && finishLink(c, o, link))
                return true;
        }
        return false;
    }

    double CurveBiRRT::maxLinkLength() const
    {
        // A connection may be longer than the car: it is split into pieces below (every edge of the
        // path stays shorter than the car), and a longer curve turns and changes curvature more gently.
        return std::max(space_->vehicle().length, LINK_LENGTH_FACTOR * connectionRadius_);
    }

    bool CurveBiRRT::finishLink(Motion *m, Motion *o, const CubicCurvatureCurve &link)
    {
        // The link was solved in m's driving frame; for a goal-tree m it is the forward curve reversed.
        Motion *a = m->tag == START_TREE_TAG ? m : o;
        Motion *b = m->tag == START_TREE_TAG ? o : m;
        const CubicCurvatureCurve forward = m->tag == START_TREE_TAG ? link : link.reversed();
        if (!validator_->checkEdge(a->node, forward))
            return false;
        // Equal pieces, each shorter than MAX_EDGE_CAR_FRACTION of the car: the timing layer relies on short edges.
        // The pieces' states are path vertices: each must pass the validity checker (and a user's motion
        // validator each piece) before any joins the tree.
        const std::vector<CurveSegment> pieces =
            splitCurve(a->node, forward, MAX_EDGE_CAR_FRACTION * space_->vehicle().length);
        std::vector<Motion *> mids;
        bool valid = true;
        for (std::size_t k = 1; k < pieces.size() && valid; ++k)
        {
            Motion *from = mids.empty() ? a : mids.back();
            auto *mid = newMotion();
            mid->tag = START_TREE_TAG;
            mid->parent = from;
            mid->curve = pieces[k - 1].curve;
            mid->node = pieces[k].start;
            mid->node.s = 0.0;
            mid->state = si_->allocState();
            CurvatureStateSpace::fromNode(mid->node, mid->state);
            mids.push_back(mid);
            valid = si_->isValid(mid->state) && userAcceptsEdge(from, mid);
        }
        Motion *last = mids.empty() ? a : mids.back();
        if (!valid || !userAcceptsEdge(last, b))
        {
            for (Motion *mid : mids)
            {
                si_->freeState(mid->state);
                delete mid;
            }
            return false;
        }
        for (Motion *mid : mids)
        {
            tStart_->add(mid);
            ++nodes_;
        }
        buildSolution(last, b, pieces.back().curve);
        return true;
    }

    void CurveBiRRT::buildSolution(Motion *startSide, Motion *goalSide, const CubicCurvatureCurve &link)
    {
        std::vector<Motion *> chain;
        for (Motion *m = startSide; m; m = m->parent)
            chain.push_back(m);
        std::reverse(chain.begin(), chain.end());
        const std::size_t startCount = chain.size();
        for (Motion *m = goalSide; m; m = m->parent)
            chain.push_back(m);

        solution_.clear();
        double s = 0.0;
        const auto push = [&](const PathNode &from, const CubicCurvatureCurve &curve)
        {
            CurveSegment seg{from, curve};
            seg.start.s = s;
            s += curve.length();
            solution_.push_back(seg);
        };
        for (std::size_t i = 1; i < startCount; ++i)
            push(chain[i - 1]->node, chain[i]->curve);
        push(startSide->node, link);
        for (std::size_t i = startCount; i + 1 < chain.size(); ++i)
            push(chain[i]->node, chain[i]->curve);

        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        for (const Motion *m : chain)
            path->append(m->state);
        links_.emplace_back(startSide, goalSide);
        pdef_->addSolutionPath(path, false, 0.0, getName());
    }

    ob::PlannerStatus CurveBiRRT::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
        if (!goal)
        {
            OMPL_ERROR("%s: Unknown type of goal (needs a GoalSampleableRegion)", getName().c_str());
            return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        }
        while (const ob::State *st = pis_.nextStart())
            addRoot(tStart_, st, START_TREE_TAG);
        if (tStart_->size() == 0)
        {
            OMPL_ERROR("%s: No valid start state (in collision, out of bounds or |kappa| > kmax)", getName().c_str());
            return ob::PlannerStatus::INVALID_START;
        }
        if (!goal->couldSample())
        {
            OMPL_ERROR("%s: Insufficient states in sampleable goal region", getName().c_str());
            return ob::PlannerStatus::INVALID_GOAL;
        }
        // A solve that starts without goal roots draws the region's goal list from its beginning, so
        // that solve() after clear() roots the same goal trees (same seed, same path).
        if (auto *region = dynamic_cast<PoseGoalRegion *>(goal); region && tGoal_->size() == 0)
            region->restartSampling();
        if (!mixture_)
            mixture_ = std::make_unique<GaussianMixtureSampler>(mixtureSigma_);
        OMPL_INFORM("%s: Starting planning with %u states already in datastructure", getName().c_str(),
                    static_cast<unsigned>(tStart_->size() + tGoal_->size()));

        // Without goal roots, wait for goal samples only while new ones may come: every sample of a goal
        // with a fixed list (PoseGoalRegion) drawn and invalid is INVALID_GOAL at once, not after the time
        // limit; a GoalLazySamples that is still sampling is waited for, as OMPL's planners do.
        const auto *lazy = dynamic_cast<const ob::GoalLazySamples *>(goal);
        const ob::PlannerTerminationCondition goalWait = ob::plannerOrTerminationCondition(
            ptc, ob::PlannerTerminationCondition(
                     [this, lazy] { return !pis_.haveMoreGoalStates() && !(lazy && lazy->isSampling()); }));
        bool solved = false;
        while (!ptc)
        {
            if (tGoal_->size() == 0 || pis_.getSampledGoalsCount() < tGoal_->size() / 2)
            {
                const ob::State *st = tGoal_->size() == 0 ? pis_.nextGoal(goalWait) : pis_.nextGoal();
                if (st)
                {
                    Motion *root = addRoot(tGoal_, st, GOAL_TREE_TAG);
                    updateClosestPair(root, tStart_);
                    if (connect(root, tStart_))
                    {
                        solved = true;
                        break;
                    }
                }
                if (tGoal_->size() == 0)
                {
                    // Still waiting for a goal sample that may come: a timeout, not an invalid goal.
                    if (ptc && pis_.haveMoreGoalStates())
                        break;
                    OMPL_ERROR("%s: No valid goal state (in collision, out of bounds or |kappa| > kmax)",
                               getName().c_str());
                    return ob::PlannerStatus::INVALID_GOAL;
                }
            }
            if (!ellipse_)
            {
                // The first start and goal roots (creation order: a tree's own list order is not reproducible).
                const Motion *s0 = nullptr, *g0 = nullptr;
                for (const Motion *m : motionsInCreationOrder(tStart_))
                    if (!m->parent && !s0)
                        s0 = m;
                for (const Motion *m : motionsInCreationOrder(tGoal_))
                    if (!m->parent && !g0)
                        g0 = m;
                ellipseFoci_ = {Eigen::Vector2d(s0->node.pose.x, s0->node.pose.y),
                                Eigen::Vector2d(g0->node.pose.x, g0->node.pose.y)};
                ellipse_ = std::make_unique<EllipseSampler>(ellipseFoci_[0], ellipseFoci_[1], eccentricity_,
                                                            2.0 * space_->vehicle().length);
            }
            else if (ellipseGrowthIterations_ > 0 && iterations_ % ellipseGrowthIterations_ == 0)
                growEllipse();
            ++iterations_;
            // Grow the smaller tree (measured better than alternating): a tree boxed in by obstacles,
            // whose extensions mostly fail, keeps getting turns to find its way out.
            const bool growStart = tStart_->size() <= tGoal_->size();
            Tree &tree = growStart ? tStart_ : tGoal_;
            Tree &other = growStart ? tGoal_ : tStart_;

            const Eigen::Vector2d target = drawSample();
            query_.node.pose = Pose2{target.x(), target.y(), 0.0};
            Motion *near = nearestForward(tree, target);
            Motion *m = near ? extend(near, target) : nullptr;
            if (!m)
                continue;
            tree->add(m);
            ++nodes_;
            updateClosestPair(m, other);
            if (connect(m, other) || steerConnect(m, other))
            {
                solved = true;
                break;
            }
        }
        OMPL_INFORM("%s: Created %u states (%u start + %u goal) in %lu iterations", getName().c_str(),
                    static_cast<unsigned>(tStart_->size() + tGoal_->size()), static_cast<unsigned>(tStart_->size()),
                    static_cast<unsigned>(tGoal_->size()), iterationCount());
        return solved ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
    }

    std::vector<CurveSegment> CurveBiRRT::treeEdges(int tag) const
    {
        std::vector<CurveSegment> out;
        for (const Motion *m : motionsInCreationOrder(tag == START_TREE_TAG ? tStart_ : tGoal_))
        {
            if (!m->parent)
                continue;
            out.push_back(CurveSegment{tag == START_TREE_TAG ? m->parent->node : m->node, m->curve});
        }
        return out;
    }

    void CurveBiRRT::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        for (const Motion *m : motionsInCreationOrder(tStart_))
        {
            const ob::PlannerDataVertex v(m->state, START_TREE_TAG);
            if (!m->parent)
                data.addStartVertex(v);
            else
                data.addEdge(ob::PlannerDataVertex(m->parent->state, START_TREE_TAG), v);
        }
        for (const Motion *m : motionsInCreationOrder(tGoal_))
        {
            const ob::PlannerDataVertex v(m->state, GOAL_TREE_TAG);
            if (!m->parent)
                data.addGoalVertex(v);
            else // driving direction: from this node towards its parent (and the goal)
                data.addEdge(v, ob::PlannerDataVertex(m->parent->state, GOAL_TREE_TAG));
        }
        for (const auto &[startSide, goalSide] : links_) // every solution's link, not only the last one
            data.addEdge(ob::PlannerDataVertex(startSide->state, START_TREE_TAG),
                         ob::PlannerDataVertex(goalSide->state, GOAL_TREE_TAG));
        data.properties["iterations INTEGER"] = std::to_string(iterationCount());
        data.properties["nodes INTEGER"] = std::to_string(nodeCount());
        data.properties["tree distance REAL"] = ompl::toString(treeDistance());
    }
} // namespace lastmile
