#include "lastmile/ompl_ext/planner/CurveBiRRT.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <typeinfo>
#include <utility>

#include <ompl/base/goals/GoalLazySamples.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "PlanarNorm.h"
#include "lastmile/ompl_ext/planner/BestByScore.h"
#include "lastmile/ompl_ext/planner/CurveLibraryCache.h"
#include "lastmile/ompl_ext/planner/CurveRoutePath.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/planner/TreeConnector.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        /** Euclidean nearest nodes among which the forward-aware nearest node is chosen. */
        constexpr std::size_t NEAREST_CANDIDATES = 16;
        // Below these no pair of nodes is ever connectable (the planner could only time out), so they are
        // rejected like any out-of-range value; they are the lower ends of the declared range suggestions.
        constexpr double MIN_CONNECTION_RADIUS = 0.1;
        constexpr double MIN_CONNECTION_ANGLE = 0.05;
        /** Cell side of the trees' planar grid, in car lengths (1 m for the default car). */
        constexpr double NEIGHBOUR_CELL_FRACTION = 0.25;
        /** Curves tried per extension before the iteration gives up (the first is the paper's choice). */
        constexpr int EXTEND_ATTEMPTS = 3;
        /** The sampling ellipse's smallest semi-major axis, in car lengths (start and goal may be close). */
        constexpr double ELLIPSE_MIN_SEMI_MAJOR_CARS = 2.0;
        /** Curvatures within this (1/m) count as the same in duplicate pruning. */
        constexpr double DUPLICATE_CURVATURE_TOLERANCE = 1e-9;
        /** Relative rounding allowance of a distance as a lower bound on a cost computed in a rotated frame. */
        constexpr double COST_BOUND_SLACK = 1.0 - 1e-12;
        /** The largest finite improvement_time, s. */
        constexpr double MAX_IMPROVEMENT_TIME = 1e9;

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
        : ob::Planner(si, "CurveBiRRT"), treeDistance_(std::numeric_limits<double>::infinity()),
          bestCost_(std::numeric_limits<double>::infinity())
    {
        specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
        specs_.directed = true;
        specs_.approximateSolutions = false;
        specs_.optimizingPaths = false; // true with improvement_time > 0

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
        declareParam<double>("connection_guess_factor", this, &CurveBiRRT::setConnectionGuessFactor,
                             &CurveBiRRT::getConnectionGuessFactor, "0.:0.1:10.");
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
        declareParam<double>("improvement_time", this, &CurveBiRRT::setImprovementTime, &CurveBiRRT::getImprovementTime,
                             "0.:0.01:10.");
        declareParam<bool>("reverse", this, &CurveBiRRT::setReverse, &CurveBiRRT::getReverse, "0,1");
        declareParam<double>("reverse_weight", this, &CurveBiRRT::setReverseWeight, &CurveBiRRT::getReverseWeight,
                             "1.:0.5:10.");
        declareParam<double>("cusp_penalty", this, &CurveBiRRT::setCuspPenalty, &CurveBiRRT::getCuspPenalty,
                             "0.:1.:50.");
        declareParam<double>("turn_probability", this, &CurveBiRRT::setTurnProbability, &CurveBiRRT::getTurnProbability,
                             "0.:0.05:1.");

        addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterationCount()); });
        addPlannerProgressProperty("nodes INTEGER", [this] { return std::to_string(nodeCount()); });
        addPlannerProgressProperty("tree distance REAL", [this] { return ompl::toString(treeDistance()); });
        addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(bestCost()); });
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
        sampler_.resetMixture(); // rebuilt by the next solve
    }

    void CurveBiRRT::setEccentricity(double e)
    {
        if (!(e > 0.0 && e < 1.0))
            throw std::invalid_argument("CurveBiRRT: eccentricity must be in (0, 1), got " + std::to_string(e));
        eccentricity_ = e;
        sampler_.resetEllipse(); // rebuilt (unit growth) by the next solve: a change takes effect without clear()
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

    void CurveBiRRT::setConnectionGuessFactor(double factor)
    {
        requireFinite(factor, 0.0, 1e6, "connection_guess_factor");
        connectionGuessFactor_ = factor;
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

    void CurveBiRRT::setGuideSampler(GuideSampler guide, double probability)
    {
        if (!(probability >= 0.0 && probability <= 1.0))
            throw std::invalid_argument("CurveBiRRT: the guide probability must be in [0, 1]");
        guide_ = std::move(guide);
        guideProbability_ = guide_ ? probability : 0.0;
    }

    void CurveBiRRT::setSeed(unsigned int seed)
    {
        seed_ = seed;
        if (seed_ != 0)
            rng_.setLocalSeed(seed_);
    }

    void CurveBiRRT::setImprovementTime(double seconds)
    {
        // Infinity: improve until the termination condition. Finite values above MAX_IMPROVEMENT_TIME would
        // overflow OMPL's deadline (now + time in nanoseconds) and end the improvement at once.
        if (!(seconds >= 0.0 && (seconds <= MAX_IMPROVEMENT_TIME || std::isinf(seconds))))
            throw std::invalid_argument("CurveBiRRT: improvement_time must be in [0, 1e9] s or infinity, got " +
                                        std::to_string(seconds));
        improvementTime_ = seconds;
        specs_.optimizingPaths = isAnytime();
    }

    void CurveBiRRT::setReverse(bool on)
    {
        reverse_ = on;
        setup_ = false; // setup() sets the space's reversing mode
    }

    void CurveBiRRT::setReverseWeight(double weight)
    {
        ReversingCosts costs = reversingCosts_;
        costs.reverseWeight = weight;
        ReversingLengthObjective::requireValid(costs);
        reversingCosts_ = costs;
    }

    void CurveBiRRT::setCuspPenalty(double metres)
    {
        ReversingCosts costs = reversingCosts_;
        costs.cuspPenalty = metres;
        ReversingLengthObjective::requireValid(costs);
        reversingCosts_ = costs;
    }

    void CurveBiRRT::setTurnProbability(double p)
    {
        requireFinite(p, 0.0, 1.0, "turn_probability");
        turnProbability_ = p;
    }

    const std::vector<bool> &CurveBiRRT::directions() const
    {
        static const std::vector<bool> forwardOnly{false}, both{false, true};
        return reverse_ ? both : forwardOnly;
    }

    PathNode CurveBiRRT::drivingFrame(int tag, bool backwards, const Motion *x)
    {
        return flipsFrame(tag, backwards) ? flipped(x->node) : x->node;
    }

    CubicCurvatureCurve CurveBiRRT::edgeCurve(int tag, bool backwards, const CubicCurvatureCurve &solved)
    {
        // Start tree: the solved curve drives from the parent (backwards: in the flipped frame, so the steering
        // curvature is its mirror image). Goal tree: it drives from the node's frame to the child's, so the edge
        // child -> node is the curve read from its end (forward: flipped frames, reversed()).
        if (tag == START_TREE_TAG)
            return backwards ? solved.mirrored() : solved;
        return backwards ? backwardsCurve(solved) : solved.reversed();
    }

    CurveSegment CurveBiRRT::edgeOf(const Motion *m) const
    {
        CurveSegment seg{m->tag == START_TREE_TAG ? m->parent->node : m->node, m->curve};
        seg.start.reverse = m->reverse;
        return seg;
    }

    void CurveBiRRT::setCurveLibrary(std::shared_ptr<const CurveLibrary> library)
    {
        library_ = std::move(library);
        setup_ = false; // the entry selector is made for the library by the next setup()
    }

    void CurveBiRRT::setup()
    {
        ob::Planner::setup();
        space_ = dynamic_cast<const CurvatureStateSpace *>(si_->getStateSpace().get());
        if (!space_)
            throw ompl::Exception(getName(), "needs a lastmile::CurvatureStateSpace");
        // A motion validator of the user's own is kept and asked for every edge too (after the curve checks),
        // so that the returned path passes PathGeometric::check() with it.
        // The space's reversing mode makes its interpolate() and checkMotion() follow the reversed edges too.
        const_cast<CurvatureStateSpace *>(space_)->setReversing(reverse_);
        validator_ = curveMotionValidatorFor(si_, userMotionValidator_);
        if (userMotionValidator_)
        {
            OMPL_INFORM("%s: the motion validator is not a CurveMotionValidator: edges are checked along their "
                        "curves and then with it",
                        getName().c_str());
        }
        loadCurveLibrary();
        entries_ = std::make_unique<CurveEntrySelector>(library_);
        connector_ = std::make_unique<TreeConnector>(*this);
        // The trees' distance is motionDistance(), the Euclidean one of the node positions: a planar grid
        // answers exactly as GNAT did (ties aside: in creation order now), at a fraction of the cost.
        const auto position = [](Motion *const &m) { return std::make_pair(m->node.pose.x, m->node.pose.y); };
        const double cell = std::max(0.1, NEIGHBOUR_CELL_FRACTION * space_->vehicle().length);
        if (!tStart_)
            tStart_ = std::make_shared<PlanarGridNearestNeighbors<Motion *>>(cell, position);
        if (!tGoal_)
            tGoal_ = std::make_shared<PlanarGridNearestNeighbors<Motion *>>(cell, position);
    }

    void CurveBiRRT::loadCurveLibrary()
    {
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
        sampler_.clear();
        solution_.clear();
        firstSolution_.clear();
        closestStart_ = closestGoal_ = nullptr;
        links_.clear();
        if (connector_)
            connector_->forgetNearestNodes();
        iterations_ = 0;
        lastApproach_ = 0;
        nodes_ = 0;
        motionsCreated_ = 0;
        treeDistance_ = std::numeric_limits<double>::infinity();
        bestCost_ = std::numeric_limits<double>::infinity();
        routes_ = 0;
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
        const bool close = useMixture_ && closestStart_ && treeDistance_.load() < treeDistanceThreshold_;
        if (close && rng_.uniform01() < effectiveMixtureProbability())
            return sampler_.drawFromMixture(rng_, [this] { return potentiallyShortestPath(); });
        if (guideProbability_ > 0.0 && rng_.uniform01() < guideProbability_)
            return guide_(rng_);
        return sampler_.drawFromEllipse(rng_, space_->getBounds(), validator_->world());
    }

    std::vector<Eigen::Vector2d> CurveBiRRT::potentiallyShortestPath() const
    {
        // Start root -> ... -> closest start-tree node, then the closest goal-tree node -> ... -> goal root.
        std::vector<Eigen::Vector2d> centres;
        for (const Motion *m = closestStart_; m; m = m->parent)
            centres.emplace_back(m->node.pose.x, m->node.pose.y);
        std::reverse(centres.begin(), centres.end());
        for (const Motion *m = closestGoal_; m; m = m->parent)
            centres.emplace_back(m->node.pose.x, m->node.pose.y);
        return centres;
    }

    CurveBiRRT::Motion *CurveBiRRT::extend(Motion *near, const Eigen::Vector2d &target, bool backwards)
    {
        const CurveLibrary &lib = *library_;
        // The goal tree drives backwards into its nodes: extend the flipped node, flip the result back
        // (a reversed edge: the other way round, see drivingFrame()).
        const PathNode frame = drivingFrame(near->tag, backwards, near);
        const Pose2 rel = relativePose(frame.pose, Pose2{target.x(), target.y(), 0.0});
        const double rMax = range_ > 0.0 ? std::min(range_, lib.config().maxRadius) : lib.config().maxRadius;
        const double r =
            std::clamp(planarNorm(rel.x, rel.y), lib.config().minRadius, std::max(lib.config().minRadius, rMax));
        const double beta = std::atan2(rel.y, rel.x);
        const int level = lib.nearestCurvatureLevel(frame.kappa);

        // The paper's choice first: among the cell's unused curves, the one whose end heading points
        // most directly at the sample. When it collides, a short step in the same direction (the
        // innermost ring), then the unused curve of the node's level ending nearest the clamped target:
        // a node next to an obstacle still grows, and keeps growing until all its curves are tried.
        const CurveEntryRange cells[] = {lib.lookup(level, r, beta), lib.lookup(level, lib.config().minRadius, beta)};
        const Eigen::Vector2d aim = Eigen::Vector2d(rel.x, rel.y).normalized() * r;
        return growWithEntries(near, backwards,
                               [&](int attempt, const CurveEntrySelector::UsedEntries &used)
                               {
                                   const std::size_t best =
                                       attempt < 2 ? entries_->bestCellEntry(used, cells[attempt], rel) : lib.size();
                                   return best == lib.size() ? entries_->nearestLevelEntry(used, level, aim) : best;
                               });
    }

    CurveBiRRT::Motion *CurveBiRRT::growWithEntries(Motion *near, bool backwards, const EntryChoice &choose)
    {
        const CurveLibrary &lib = *library_;
        const PathNode frame = drivingFrame(near->tag, backwards, near);
        CurveEntrySelector::UsedEntries &used = near->usedFor(backwards);
        const bool onGrid = lib.exactCurvatureLevel(frame.kappa) >= 0;
        for (int attempt = 0; attempt < EXTEND_ATTEMPTS; ++attempt)
        {
            const std::size_t best = choose(attempt, used);
            if (best == lib.size())
            {
                near->exhaustedFor(backwards) = true;
                return nullptr;
            }
            entries_->markUsed(used, best);
            const CurveEntry &e = lib.entry(best);
            CubicCurvatureCurve curve;
            if (!extensionCurve(frame, best, onGrid, curve))
                continue;
            PathNode end = curveEnd(frame, curve);
            end.kappa = e.kappaF; // exactly the level, so the next table lookup is on the grid
            end.s = 0.0;
            if (isDuplicate(near, end, backwards))
                continue;
            if (Motion *child = makeChild(near, curve, end, backwards))
                return child;
        }
        return nullptr;
    }

    CurveBiRRT::Motion *CurveBiRRT::nodeToTurn(Tree &tree, const Eigen::Vector2d &target, double heading)
    {
        query_.node.pose = Pose2{target.x(), target.y(), 0.0};
        std::vector<Motion *> nbrs;
        tree->nearestK(&query_, NEAREST_CANDIDATES, nbrs);
        const auto headingGap = [&](const Motion *m)
        {
            return m->exhausted && m->exhaustedReverse ? std::numeric_limits<double>::infinity()
                                                       : std::abs(angleDifference(heading, m->node.pose.theta));
        };
        const ScoredItem<Motion *> chosen = bestByScore(nbrs, nothingChosen<Motion *>(nullptr), headingGap);
        // A node within the connection angle of the heading is joinable as it is: no turn needed.
        return chosen.item && chosen.score > connectionMaxAngle_ ? chosen.item : nullptr;
    }

    CurveBiRRT::Motion *CurveBiRRT::turnTowards(Tree &tree, const Eigen::Vector2d &target, double heading)
    {
        Motion *near = nodeToTurn(tree, target, heading);
        if (!near)
            return nullptr;
        // In each direction the turn that the node's driving frame needs (its heading is the body's, turned by
        // pi where the frame is flipped); the direction whose best curve comes nearer to it goes first.
        const CurveLibrary &lib = *library_;
        struct Option
        {
            bool backwards;
            double turn;
            int level;
            double miss;
        };
        std::vector<Option> options;
        for (bool backwards : directions())
        {
            if (near->exhaustedFor(backwards))
                continue;
            const PathNode frame = drivingFrame(near->tag, backwards, near);
            const double wanted = flipsFrame(near->tag, backwards) ? heading + M_PI : heading;
            const double turn = angleDifference(wanted, frame.pose.theta);
            const int level = lib.nearestCurvatureLevel(frame.kappa);
            const std::size_t best = entries_->turnEntry(near->usedFor(backwards), level, turn);
            if (best != entries_->none())
                options.push_back({backwards, turn, level, std::abs(angleDifference(turn, lib.entry(best).dtheta))});
        }
        std::stable_sort(options.begin(), options.end(),
                         [](const Option &a, const Option &b) { return a.miss < b.miss; });
        for (const Option &o : options)
        {
            if (Motion *child = growWithEntries(near, o.backwards,
                                                [&](int, const CurveEntrySelector::UsedEntries &used)
                                                { return entries_->turnEntry(used, o.level, o.turn); }))
                return child;
        }
        return nullptr;
    }

    bool CurveBiRRT::extensionCurve(const PathNode &frame, std::size_t entry, bool onGrid,
                                    CubicCurvatureCurve &curve) const
    {
        const CurveEntry &e = library_->entry(entry);
        if (onGrid)
        {
            curve = e.curve();
            return true;
        }
        // Off-grid curvature (e.g. the start's): solve online from it to the entry's end state.
        const CurveSolverResult res = space_->solver().solve(frame.kappa, e.kappaF, e.dx, e.dy, e.dtheta);
        if (!res.feasible() || !(res.curve.length() < library_->config().maxLength))
            return false;
        curve = res.curve;
        return true;
    }

    CurveBiRRT::Motion *CurveBiRRT::makeChild(Motion *parent, const CubicCurvatureCurve &curve, const PathNode &end,
                                              bool backwards)
    {
        const bool goalSide = parent->tag == GOAL_TREE_TAG;
        auto *m = newMotion();
        m->tag = parent->tag;
        m->parent = parent;
        m->node = flipsFrame(m->tag, backwards) ? flipped(end) : end;
        m->node.reverse = false;
        m->curve = edgeCurve(m->tag, backwards, curve);
        m->reverse = backwards;
        const CurveSegment edge = edgeOf(m);
        m->state = si_->allocState();
        CurvatureStateSpace::fromNode(m->node, m->state);
        if (!si_->isValid(m->state) || !validator_->checkEdge(edge.start, m->curve) ||
            !userAcceptsEdge(goalSide ? m : parent, goalSide ? parent : m))
        {
            si_->freeState(m->state);
            delete m;
            return nullptr;
        }
        return m;
    }

    bool CurveBiRRT::isDuplicate(const Motion *parent, const PathNode &end, bool backwards)
    {
        if (!(duplicateDistance_ > 0.0))
            return false;
        // A boxed-in tree otherwise piles up near-copies of its frontier (one parent's cell curves end at the
        // same point with slightly different headings), each of which is then extended and exhausted in turn;
        // without them its nodes, and the iterations that "grow the smaller tree" gives it, go elsewhere.
        const bool goalSide = parent->tag == GOAL_TREE_TAG;
        const PathNode node = flipsFrame(parent->tag, backwards) ? flipped(end) : end;
        query_.node.pose = node.pose;
        bool found = false;
        std::vector<Motion *> none; // the filter answers every node false: only whether one matched is needed
        (goalSide ? tGoal_ : tStart_)
            ->nearestR(&query_, duplicateDistance_, none,
                       [&](const Motion *o)
                       {
                           found = found ||
                                   (std::abs(angleDifference(o->node.pose.theta, node.pose.theta)) < duplicateAngle_ &&
                                    std::abs(o->node.kappa - node.kappa) < DUPLICATE_CURVATURE_TOLERANCE);
                           return false;
                       });
        return found;
    }

    bool CurveBiRRT::userAcceptsEdge(const Motion *from, const Motion *to) const
    {
        return !userMotionValidator_ || userMotionValidator_->checkMotion(from->state, to->state);
    }

    CurveBiRRT::Motion *CurveBiRRT::nearestForward(Tree &tree, const Eigen::Vector2d &target, bool &backwards)
    {
        query_.node.pose = Pose2{target.x(), target.y(), 0.0};
        // A forward-only car reaches what lies ahead: distance plus the turn towards the target at the
        // minimum turning radius (in the node's driving frame: flipped for the goal tree). Nodes whose
        // curves are all tried are skipped; the candidate set widens until one is found.
        const double turnRadius = 1.0 / space_->vehicle().maxCurvature;
        const auto reach = [&](const Motion *m, bool back)
        {
            if (back ? m->exhaustedReverse : m->exhausted)
                return std::numeric_limits<double>::infinity();
            const PathNode frame = drivingFrame(m->tag, back, m);
            const Pose2 rel = relativePose(frame.pose, query_.node.pose);
            return planarNorm(rel.x, rel.y) + turnRadius * std::abs(std::atan2(rel.y, rel.x));
        };
        // With reversing, the cheaper direction, a change of direction at a node that is not a root (a cusp)
        // penalised as the route cost does (still at least the distance). A reversed reach is not weighted:
        // weighted, the trees of a dead end grow almost only forward (2 % of the edges reversed) and seldom
        // reach a common heading.
        const auto directedReach = [&](const Motion *m, bool back)
        {
            const double cusp = m->parent && m->reverse != back ? reversingCosts_.cuspPenalty : 0.0;
            return reach(m, back) + cusp;
        };
        const auto cost = [&](const Motion *m)
        {
            if (!reverse_)
                return reach(m, false);
            return std::min(directedReach(m, false), directedReach(m, true));
        };
        std::vector<Motion *> nbrs;
        for (std::size_t k = NEAREST_CANDIDATES;; k *= 4)
        {
            tree->nearestK(&query_, k, nbrs);
            // bestByScore(); the nodes come nearest first and a cost is at least the distance (up to rounding):
            // once a node's distance exceeds the best cost, no later node can be cheaper.
            ScoredItem<Motion *> best = nothingChosen<Motion *>(nullptr);
            for (Motion *m : nbrs)
            {
                if (motionDistance(m, &query_) * COST_BOUND_SLACK > best.score)
                    break;
                const double c = cost(m);
                if (c < best.score)
                    best = {m, c};
            }
            if (best.item || nbrs.size() < k)
            {
                backwards = best.item && reverse_ && directedReach(best.item, true) < directedReach(best.item, false);
                return best.item;
            }
        }
    }

    void CurveBiRRT::updateClosestPair(Motion *m, Tree &other)
    {
        if (other->size() == 0)
            return;
        std::vector<Motion *> nearest;
        connector_->nearestNodes(m, other, 1, nearest);
        Motion *o = nearest.front();
        const double d = motionDistance(m, o);
        if (d < treeDistance_.load())
        {
            treeDistance_ = d;
            lastApproach_ = iterations_.load();
            closestStart_ = m->tag == START_TREE_TAG ? m : o;
            closestGoal_ = m->tag == START_TREE_TAG ? o : m;
            sampler_.markMixtureStale();
        }
    }

    bool CurveBiRRT::finishLink(Motion *m, Motion *o, const CubicCurvatureCurve &link, bool backwards)
    {
        // The link was solved in m's driving frame (drivingFrame()); edgeCurve() gives it in driving order.
        Motion *a = m->tag == START_TREE_TAG ? m : o;
        Motion *b = m->tag == START_TREE_TAG ? o : m;
        const CubicCurvatureCurve forward = edgeCurve(m->tag, backwards, link);
        PathNode from = a->node;
        from.reverse = backwards;
        if (!validator_->checkEdge(from, forward))
            return false;
        // Equal pieces, each shorter than MAX_EDGE_CAR_FRACTION of the car: the timing layer relies on short edges.
        // The pieces' states are path vertices: each must pass the validity checker (and a user's motion
        // validator each piece) before any joins the tree.
        const std::vector<CurveSegment> pieces =
            splitCurve(from, forward, MAX_EDGE_CAR_FRACTION * space_->vehicle().length);
        std::vector<Motion *> mids;
        bool valid = true;
        for (std::size_t k = 1; k < pieces.size() && valid; ++k)
        {
            Motion *from = mids.empty() ? a : mids.back();
            auto *mid = newMotion();
            mid->tag = START_TREE_TAG;
            mid->parent = from;
            mid->curve = pieces[k - 1].curve;
            mid->reverse = backwards;
            mid->node = pieces[k].start;
            mid->node.s = 0.0;
            mid->node.reverse = false;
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
        buildSolution(last, b, pieces.back().curve, backwards);
        return true;
    }

    void CurveBiRRT::buildSolution(Motion *startSide, Motion *goalSide, const CubicCurvatureCurve &link, bool backwards)
    {
        std::vector<Motion *> chain;
        for (Motion *m = startSide; m; m = m->parent)
            chain.push_back(m);
        std::reverse(chain.begin(), chain.end());
        const std::size_t startCount = chain.size();
        for (Motion *m = goalSide; m; m = m->parent)
            chain.push_back(m);

        std::vector<CurveSegment> segments;
        double s = 0.0;
        const auto push = [&](const PathNode &from, const CubicCurvatureCurve &curve, bool reverse)
        {
            CurveSegment seg{from, curve};
            seg.start.s = s;
            seg.start.reverse = reverse;
            s += curve.length();
            segments.push_back(seg);
        };
        for (std::size_t i = 1; i < startCount; ++i)
            push(chain[i - 1]->node, chain[i]->curve, chain[i]->reverse);
        push(startSide->node, link, backwards);
        for (std::size_t i = startCount; i + 1 < chain.size(); ++i)
            push(chain[i]->node, chain[i]->curve, chain[i]->reverse);

        std::vector<const ob::State *> states;
        for (const Motion *m : chain)
            states.push_back(m->state);
        const auto path = std::make_shared<CurveRoutePath>(si_, states, totalLength(segments));
        links_.emplace_back(startSide, goalSide);
        ++routes_;
        const ob::Cost cost = routeCost(segments, *path);
        // Off: every join is the solution (one per solve); anytime: a candidate, kept when better.
        if (isAnytime() && !solution_.empty() && !objective_->isCostBetterThan(cost, ob::Cost(bestCost_.load())))
            return;
        recordSolution(std::move(segments), path, cost);
    }

    void CurveBiRRT::recordSolution(std::vector<CurveSegment> segments,
                                    const std::shared_ptr<ompl::geometric::PathGeometric> &path, ob::Cost cost)
    {
        if (firstSolution_.empty())
            firstSolution_ = segments;
        solution_ = std::move(segments);
        bestCost_ = cost.value();
        pdef_->addSolutionPath(path, false, 0.0, getName());
        if (const ob::ReportIntermediateSolutionFn &report = pdef_->getIntermediateSolutionCallback())
        {
            const std::vector<ob::State *> &states = path->getStates();
            report(this, std::vector<const ob::State *>(states.begin(), states.end()), cost);
        }
        if (isAnytime() && sampler_.hasEllipse()) // else focused when the ellipse is made
            sampler_.focusEllipse(informedDiameter());
    }

    ob::Cost CurveBiRRT::routeCost(const std::vector<CurveSegment> &segments,
                                   const ompl::geometric::PathGeometric &path) const
    {
        // The path length objective sums distance(), which is each edge curve's arc length: summed
        // directly, without solving every edge again. With reversing, reversed metres and cusps cost more.
        if (const auto *reversing = dynamic_cast<const ReversingLengthObjective *>(objective_.get()))
            return ob::Cost(ReversingLengthObjective::routeCost(segments, reversing->costs()));
        if (objectiveIsLength_ && reverse_)
            return ob::Cost(ReversingLengthObjective::routeCost(segments, reversingCosts_));
        return objectiveIsLength_ ? ob::Cost(totalLength(segments)) : path.cost(objective_);
    }

    double CurveBiRRT::informedDiameter() const
    {
        // A route's length is at most its reversing cost (weight >= 1, penalty >= 0): a better route by
        // that cost is shorter than the best cost, not necessarily than the best route's length.
        const bool weighed = reverse_ && (objectiveIsLength_ ||
                                          dynamic_cast<const ReversingLengthObjective *>(objective_.get()) != nullptr);
        return weighed ? bestCost_.load() : totalLength(solution_);
    }

    bool CurveBiRRT::objectiveSatisfied() const
    {
        return !solution_.empty() && objective_->isSatisfied(ob::Cost(bestCost_.load()));
    }

    ob::PlannerStatus CurveBiRRT::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
        const ob::PlannerStatus ready = startSolve(goal);
        if (ready != ob::PlannerStatus::UNKNOWN)
            return ready;
        objective_ = pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective()
                                                       : std::make_shared<ob::PathLengthOptimizationObjective>(si_);
        objectiveIsLength_ = typeid(*objective_) == typeid(ob::PathLengthOptimizationObjective);
        sampler_.ensureMixture(mixtureSigma_);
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
        while (!solved && !ptc)
        {
            const GoalRootStep step = addGoalRootIfDue(ptc, goalWait);
            if (step == GoalRootStep::NoValidGoal)
                return ob::PlannerStatus::INVALID_GOAL;
            solved = step == GoalRootStep::Joined;
            if (solved || step == GoalRootStep::TimedOut)
                break;
            updateSamplingEllipse();
            ++iterations_;
            solved = growSmallerTree();
        }
        if (solved && isAnytime())
            improveSolution(ptc);
        OMPL_INFORM("%s: Created %u states (%u start + %u goal) in %lu iterations", getName().c_str(),
                    static_cast<unsigned>(tStart_->size() + tGoal_->size()), static_cast<unsigned>(tStart_->size()),
                    static_cast<unsigned>(tGoal_->size()), iterationCount());
        return solved ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
    }

    void CurveBiRRT::improveSolution(const ob::PlannerTerminationCondition &ptc)
    {
        const ob::PlannerTerminationCondition stop =
            std::isinf(improvementTime_)
                ? ptc
                : ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(improvementTime_));
        const unsigned long routesBefore = routes_;
        const double firstCost = bestCost_.load();
        if (sampler_.hasEllipse()) // the solution may come from a solve before anytime mode was on
            sampler_.focusEllipse(informedDiameter());
        while (!stop && !objectiveSatisfied())
        {
            // Goal roots keep coming as in the search for the first solution; a join is a candidate route.
            addGoalRootIfDue(stop, stop);
            updateSamplingEllipse();
            ++iterations_;
            growSmallerTree();
        }
        OMPL_INFORM("%s: %lu more routes, best cost %g (first %g)", getName().c_str(), routes_ - routesBefore,
                    bestCost_.load(), firstCost);
    }

    ob::PlannerStatus CurveBiRRT::startSolve(ob::GoalSampleableRegion *goal)
    {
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
        return ob::PlannerStatus::UNKNOWN;
    }

    CurveBiRRT::GoalRootStep CurveBiRRT::addGoalRootIfDue(const ob::PlannerTerminationCondition &ptc,
                                                          const ob::PlannerTerminationCondition &goalWait)
    {
        if (tGoal_->size() != 0 && pis_.getSampledGoalsCount() >= tGoal_->size() / 2)
            return GoalRootStep::Continue;
        if (const ob::State *st = tGoal_->size() == 0 ? pis_.nextGoal(goalWait) : pis_.nextGoal())
        {
            Motion *root = addRoot(tGoal_, st, GOAL_TREE_TAG);
            updateClosestPair(root, tStart_);
            if (connector_->connect(root, tStart_))
                return GoalRootStep::Joined;
        }
        if (tGoal_->size() != 0)
            return GoalRootStep::Continue;
        // Still waiting for a goal sample that may come: a timeout, not an invalid goal.
        if (ptc && pis_.haveMoreGoalStates())
            return GoalRootStep::TimedOut;
        OMPL_ERROR("%s: No valid goal state (in collision, out of bounds or |kappa| > kmax)", getName().c_str());
        return GoalRootStep::NoValidGoal;
    }

    void CurveBiRRT::updateSamplingEllipse()
    {
        if (sampler_.hasEllipse())
        {
            if (ellipseGrowthIterations_ > 0 && iterations_ % ellipseGrowthIterations_ == 0)
                sampler_.growEllipse(space_->getBounds());
            return;
        }
        // The first start and goal roots (creation order: a tree's own list order is not reproducible).
        const auto firstRoot = [](const Tree &tree)
        {
            const std::vector<Motion *> motions = motionsInCreationOrder(tree);
            return *std::find_if(motions.begin(), motions.end(), [](const Motion *m) { return !m->parent; });
        };
        const Motion *s0 = firstRoot(tStart_), *g0 = firstRoot(tGoal_);
        startRootHeading_ = s0->node.pose.theta;
        goalRootHeading_ = g0->node.pose.theta;
        sampler_.startEllipse(Eigen::Vector2d(s0->node.pose.x, s0->node.pose.y),
                              Eigen::Vector2d(g0->node.pose.x, g0->node.pose.y), eccentricity_,
                              ELLIPSE_MIN_SEMI_MAJOR_CARS * space_->vehicle().length);
        if (isAnytime() && !solution_.empty())
            sampler_.focusEllipse(informedDiameter());
    }

    bool CurveBiRRT::growSmallerTree()
    {
        // Grow the smaller tree (measured better than alternating): a tree boxed in by obstacles,
        // whose extensions mostly fail, keeps getting turns to find its way out.
        const bool growStart = tStart_->size() <= tGoal_->size();
        Tree &tree = growStart ? tStart_ : tGoal_;
        Tree &other = growStart ? tGoal_ : tStart_;
        const Eigen::Vector2d target = drawSample();
        Motion *m = nullptr;
        // With reversing, some iterations are turning steps; one that finds no node to turn, or no valid
        // curve, extends towards the sample instead.
        if (reverse_ && rng_.uniform01() < turnProbability_)
            m = turnTowards(tree, target, growStart ? goalRootHeading_ : startRootHeading_);
        if (!m)
        {
            bool backwards = false;
            Motion *near = nearestForward(tree, target, backwards);
            m = near ? extend(near, target, backwards) : nullptr;
        }
        if (!m)
            return false;
        tree->add(m);
        ++nodes_;
        connector_->prefetchNearestNodes(m, other); // for the three steps below
        updateClosestPair(m, other);
        return connector_->connect(m, other) || connector_->steerConnect(m, other);
    }

    std::vector<CurveSegment> CurveBiRRT::treeEdges(int tag) const
    {
        std::vector<CurveSegment> out;
        for (const Motion *m : motionsInCreationOrder(tag == START_TREE_TAG ? tStart_ : tGoal_))
        {
            if (!m->parent)
                continue;
            out.push_back(edgeOf(m));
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
        data.properties["best cost REAL"] = ompl::toString(bestCost());
    }
} // namespace lastmile
