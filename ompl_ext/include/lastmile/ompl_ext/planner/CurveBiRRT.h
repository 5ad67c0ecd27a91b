#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "lastmile/core/PathNode.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/objectives/ReversingLengthObjective.h"
#include "lastmile/ompl_ext/planner/CurveBiRRTSampler.h"
#include "lastmile/ompl_ext/planner/CurveEntrySelector.h"
#include "lastmile/ompl_ext/planner/PlanarGridNearestNeighbors.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile
{
    class CurvatureStateSpace;
    class CurveMotionValidator;
    class TreeConnector;

    /**
     * @anchor gCurveBiRRT
     * @par Short description
     * \brief The paper's modified bi-RRT (its Algorithms 1-3) as an OMPL planner, for a
     * CurvatureStateSpace: every edge is a cubic-curvature curve, the path is driven forward (with
     * reversing on, also backwards, see below) and its curvature is continuous everywhere.
     *
     * @par External documentation
     * Y. Chen, H. Ye and M. Liu, Hierarchical Trajectory Planning for Autonomous Driving in Low-speed
     * Driving Scenarios Based on RRT and Optimization (Algorithms 1-3: the modified bi-RRT, the Gaussian
     * mixture sampling, the curve extension and connection).
     *
     * @par Details
     * Loop: sample a point (uniform in an ellipse with foci start and goal, or, once the trees are
     * closer than d_th and with probability p_th, from a Gaussian mixture on the nodes of the
     * potentially shortest path start -> ... -> closest pair -> ... -> goal); take the nearest node
     * (Euclidean) of the current tree; extend it with the table curve that best fits the direction
     * (r clamped to [r_min, min(range, r_max)], beta to the table's span; among the cell's curves the
     * one whose end heading points most directly at the sample; each curve at most once per node);
     * insert; try to connect to the other tree's nodes within the connection radius whose bearing
     * and heading change are within connection_max_angle, by solving the boundary-value problem
     * online (a connection must also respect the limits and be shorter than the car); when none
     * joins the trees, a steering connection (RRT-Connect's "connect" for a car): grow the new node's
     * tree a few table curves towards the pose of the best-placed nearby node of the other tree,
     * trying the direct link after each step. Then grow the smaller tree next (not the paper's strict
     * alternation: a tree boxed in by obstacles keeps getting turns).
     *
     * The goal tree grows with curves that end at its nodes: a node is flipped (theta + pi, -kappa),
     * extended with a table curve, and the result flipped back; the forward edge is the reversed
     * curve. A node whose curvature is not a table level (a start with arbitrary curvature) is
     * extended by solving the curve from its curvature to the chosen entry's end online.
     *
     * Randomness: the planner's own ompl::RNG. With parameter seed != 0 it is seeded with it at
     * construction, at setSeed() and at clear(): the same seed, problem and parameters give the same
     * path. With seed 0 it is a default ompl::RNG, drawn from OMPL's global seed
     * (ompl::RNG::setSeed()), reproducible only when the program creates its OMPL objects in the
     * same order.
     *
     * Anytime (opt-in, parameter improvement_time > 0): after the first solution the trees keep growing
     * until the termination condition, the improvement time or the ProblemDefinition's optimization
     * objective (path length when it has none) is satisfied by the best route. The ellipse samples
     * come from the informed set of the best route (foci the first start and goal roots, transverse
     * diameter its length), the mixture's as before. Every join of the trees is a candidate route; a
     * route better by the objective becomes the solution, goes to the ProblemDefinition (and its
     * intermediate solution callback) and to the "best cost" progress property. Off (the default) the
     * planner stops at the first join.
     *
     * The parts: CurveBiRRTSampler draws the samples, CurveEntrySelector chooses the table curves and
     * TreeConnector joins the trees; this class owns the trees and runs the loop.
     *
     * Reversing (opt-in, parameter reverse; setup() sets the space's reversing mode to it): both trees
     * grow and join in either direction, and the direction may change only at tree nodes (cusps: the car
     * stops there, and as the node's curvature is shared by its edges it does not steer while standing).
     * A node is extended backwards in its travel frame: the body frame turned by pi with the curvature
     * negated, so the table and the boundary-value solver serve reversed edges (for the goal tree, whose
     * forward edges use the flipped frame, the unflipped one). The nearest node of a sample and its
     * direction are chosen by the reach cost of each direction (both alike, plus cusp_penalty where the
     * direction would change at a node; reverse_weight weighs routes, not the exploration); the direct connections are
     * tried forward first. With probability turn_probability an iteration is a turning step instead: of the nodes
     * nearest the sample, the one whose heading is nearest to the other tree's first root's grows by the table curve
     * that turns it nearest to that heading, ends straighter preferred (a cusp keeps the curvature, and a curved end
     * would first turn the car back after it), in the better direction; a node already within connection_max_angle
     * of that heading, or a step without a valid curve, makes it an ordinary extension. Without these steps the trees
     * of a street narrower than a U-turn, where each move turns the car a little, keep to their own headings. Routes
     * are compared by ReversingLengthObjective's route cost (reverse_weight per reversed metre, cusp_penalty per cusp)
     * when the objective is path length, or by that objective itself. Off (the default), the planner is exactly the
     * forward-only one.
     *
     * Errors: the parameter setters throw std::invalid_argument for a value out of range, setup() throws
     * ompl::Exception (no CurvatureStateSpace, a curve library that cannot be loaded or was made for another
     * vehicle), and solve() never throws for the problem: it logs with OMPL_ERROR and returns the
     * PlannerStatus (UNRECOGNIZED_GOAL_TYPE, INVALID_START, INVALID_GOAL, TIMEOUT, EXACT_SOLUTION).
     */
    class CurveBiRRT : public ompl::base::Planner
    {
    public:
        /** \brief A sample drawn during solve(), kept for pictures. */
        using Sample = CurveBiRRTSampler::Sample;

        /** \brief Tags of the two trees in getPlannerData(). */
        static constexpr int START_TREE_TAG = 1;
        static constexpr int GOAL_TREE_TAG = 2;

        explicit CurveBiRRT(const ompl::base::SpaceInformationPtr &si);
        ~CurveBiRRT() override;

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        void clear() override;
        /** \brief Loads the curve library if none was set. \throws ompl::Exception for a non-CurvatureStateSpace */
        void setup() override;
        /** \brief Both trees (tags 1 and 2), edges in the driving direction, plus the connection edge. */
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /** \brief Upper clamp of the extension distance r (0: the table's largest radius), m. */
        void setRange(double range);
        double getRange() const { return range_; }
        /** \brief d_th: the mixture is used only once the trees are closer than this, m. */
        void setTreeDistanceThreshold(double d);
        double getTreeDistanceThreshold() const { return treeDistanceThreshold_; }
        /** \brief p_th: probability of a mixture sample once the trees are close. */
        void setMixtureProbability(double p);
        double getMixtureProbability() const { return mixtureProbability_; }
        /** \brief Standard deviation of the mixture's Gaussians, m. */
        void setMixtureSigma(double sigma);
        double getMixtureSigma() const { return mixtureSigma_; }
        /** \brief Eccentricity in (0, 1) of the uniform sampling ellipse (smaller: larger region). */
        void setEccentricity(double e);
        double getEccentricity() const { return eccentricity_; }
        /**
         * \brief Iterations without a solution after which the sampling ellipse grows by 1.25 (semi-major
         * axis), repeatedly, until it covers the bounds; 0: never (the paper's fixed ellipse).
         */
        void setEllipseGrowthIterations(unsigned int iterations);
        unsigned int getEllipseGrowthIterations() const { return ellipseGrowthIterations_; }
        /**
         * \brief Iterations without the trees getting closer after which the mixture probability is
         * halved, repeatedly (the mixture bets on the closest pair, which may have no feasible curve
         * between them); the next approach restores it. 0: never (the paper's fixed p_th).
         */
        void setMixtureStallIterations(unsigned int iterations);
        unsigned int getMixtureStallIterations() const { return mixtureStallIterations_; }
        /** \brief The mixture probability in effect now: p_th halved once per stall. */
        double effectiveMixtureProbability() const;
        /** \brief Radius within which nodes of the other tree are connection candidates, m. */
        void setConnectionRadius(double r);
        double getConnectionRadius() const { return connectionRadius_; }
        /** \brief Largest bearing and heading change of a connection candidate, rad. */
        void setConnectionMaxAngle(double a);
        double getConnectionMaxAngle() const { return connectionMaxAngle_; }
        /**
         * \brief A connection curve is solved only when the boundary-value solver's initial guess for it stays
         * within this factor of the curvature and the curvature-rate limit (0: every pair that passes the
         * rough conditions is solved). Default 1.5: no guess above it gave a feasible curve on the disk worlds.
         */
        void setConnectionGuessFactor(double factor);
        double getConnectionGuessFactor() const { return connectionGuessFactor_; }
        /**
         * \brief Duplicate pruning: a table step (extension or steering step) whose end lies within this
         * distance (m) of a node of the same tree with a heading within duplicateAngle and the same
         * curvature is not added (it is marked tried, like a colliding one). 0: off (every valid step is added).
         */
        void setDuplicateDistance(double d);
        double getDuplicateDistance() const { return duplicateDistance_; }
        /** \brief Heading tolerance of duplicate pruning, rad (> 0). */
        void setDuplicateAngle(double a);
        double getDuplicateAngle() const { return duplicateAngle_; }
        /** \brief "gmm" (the paper's mixture) or "random" (ellipse only). \throws std::invalid_argument */
        void setSampling(const std::string &mode);
        std::string getSampling() const { return useMixture_ ? "gmm" : "random"; }
        /** \brief Curve library file (loaded, or generated and written when missing or stale); "" generates in memory.
         */
        void setTableFile(const std::string &file);
        const std::string &getTableFile() const { return tableFile_; }
        /**
         * \brief Time (s) to keep improving after the first solution (anytime mode); 0: off, stop at the first
         * solution; infinity: until the termination condition or the objective is satisfied.
         * \throws std::invalid_argument for a negative, NaN or finite value above 1e9
         */
        void setImprovementTime(double seconds);
        double getImprovementTime() const { return improvementTime_; }
        /** \brief True when improvement_time > 0. */
        bool isAnytime() const { return improvementTime_ > 0.0; }
        /** \brief Whether the trees may grow and join driving backwards (see the class description). */
        void setReverse(bool on);
        bool getReverse() const { return reverse_; }
        /** \brief A reversed metre costs this many metres in the route cost (>= 1). \throws std::invalid_argument */
        void setReverseWeight(double weight);
        double getReverseWeight() const { return reversingCosts_.reverseWeight; }
        /** \brief Each cusp costs this many metres in the route cost (>= 0). \throws std::invalid_argument */
        void setCuspPenalty(double metres);
        double getCuspPenalty() const { return reversingCosts_.cuspPenalty; }

        /**
         * \brief With reversing on, the probability that an iteration grows a turning step instead of an
         * extension towards the sample (see the class description); default 0.4. Off, unused.
         * \throws std::invalid_argument outside [0, 1]
         */
        void setTurnProbability(double p);
        double getTurnProbability() const { return turnProbability_; }

        /** \brief Draws a guide sample with the planner's RNG (see setGuideSampler()). */
        using GuideSampler = std::function<Eigen::Vector2d(ompl::RNG &)>;
        /**
         * \brief Samples not drawn from the mixture come from \e guide with probability \e probability (in
         * [0, 1]) instead of the ellipse, e.g. a RouteGuideSampler's points around a route; they are counted
         * in no sample statistics. An empty \e guide or probability 0 (the default): the paper's sampling,
         * with the same random sequence. \throws std::invalid_argument for a probability outside [0, 1]
         */
        void setGuideSampler(GuideSampler guide, double probability);
        double getGuideProbability() const { return guideProbability_; }

        /** \brief Seed of the planner's RNG (0: OMPL's global seeding). Reseeds now. */
        void setSeed(unsigned int seed);
        unsigned int getSeed() const { return seed_; }

        /** \brief Use this library (must be made for the space's vehicle; setup() runs again); otherwise setup() loads
         * one. */
        void setCurveLibrary(std::shared_ptr<const CurveLibrary> library);
        const std::shared_ptr<const CurveLibrary> &curveLibrary() const { return library_; }

        /**
         * \brief The samples drawn since the last clear(), in order, or an evenly thinned subset of them:
         * when MAX_KEPT_SAMPLES are kept, every other one is dropped, so after k thinnings the kept ones
         * are those drawn at multiples of 2^k (memory stays bounded in a long solve; a 30 s solve used
         * to keep 22 million, 0.7 GB). A copy: kept in a deque, which grows without the reallocation
         * spikes of a vector (14 ms at 131 000 samples) that broke the 10 ms termination promise.
         */
        std::vector<Sample> samples() const { return {sampler_.samples().begin(), sampler_.samples().end()}; }
        /** \brief Number of samples drawn since the last clear() (all of them, kept or not). */
        std::size_t sampleCount() const { return sampler_.sampleCount(); }
        /** \brief samples() is thinned when it reaches this many (see samples()). */
        static constexpr std::size_t MAX_KEPT_SAMPLES = CurveBiRRTSampler::MAX_KEPT_SAMPLES;
        /** \brief The edges of the solution, in driving order (empty before a solution); anytime: the best route. */
        const std::vector<CurveSegment> &solutionSegments() const { return solution_; }
        /** \brief The edges of the first solution since the last clear() (anytime: the route before any improvement).
         */
        const std::vector<CurveSegment> &firstSolutionSegments() const { return firstSolution_; }
        /** \brief All edges of tree \e tag (START_TREE_TAG or GOAL_TREE_TAG), in the driving direction. */
        std::vector<CurveSegment> treeEdges(int tag) const;

        /** \brief Cost of solutionSegments() by the objective (infinity before a solution). */
        double bestCost() const { return bestCost_.load(); }
        /** \brief Joins of the trees since the last clear(): the candidate routes (anytime: better ones were kept). */
        unsigned long routeCount() const { return routes_; }

        unsigned long iterationCount() const { return iterations_.load(); }
        unsigned long nodeCount() const { return nodes_.load(); }
        /** \brief Smallest distance found between the trees' nodes, m (infinity before both exist). */
        double treeDistance() const { return treeDistance_.load(); }

    protected:
        friend class TreeConnector; // grows the trees through makeChild() and finishLink()

        /** \brief A tree node: its state, the edge that reaches it and the table curves used from it. */
        struct Motion
        {
            ompl::base::State *state{nullptr};
            PathNode node;
            Motion *parent{nullptr};
            /**
             * Edge in the driving direction: start tree parent -> this (starting at parent->node), goal
             * tree this -> parent (starting at node). Unused for roots.
             */
            CubicCurvatureCurve curve;
            CurveEntrySelector::UsedEntries usedEntries; ///< the library entries already tried from this node
            bool exhausted{false};                       ///< every curve of its level tried: skipped as nearest node
            bool reverse{false}; ///< the edge (see \e curve) is driven backwards; node.reverse stays false
            CurveEntrySelector::UsedEntries usedReverseEntries; ///< as usedEntries, for backwards extensions
            bool exhaustedReverse{false};                       ///< as exhausted, backwards

            CurveEntrySelector::UsedEntries &usedFor(bool backwards)
            {
                return backwards ? usedReverseEntries : usedEntries;
            }
            bool &exhaustedFor(bool backwards) { return backwards ? exhaustedReverse : exhausted; }
            int tag{START_TREE_TAG};
            unsigned long id{0}; ///< creation order since clear()
        };
        using Tree = std::shared_ptr<PlanarGridNearestNeighbors<Motion *>>;

        /** \brief What adding a goal root in solve() came to. */
        enum class GoalRootStep
        {
            Continue,   ///< a root was added, or none was due: grow the trees
            Joined,     ///< the new root joined the trees
            TimedOut,   ///< no goal root yet, and the time is up while more may come
            NoValidGoal ///< no goal root, and none can come
        };

        void freeMemory();
        /** \brief Declare an unsigned parameter whose string value is parsed strictly (see parseWholeNumber). */
        void declareUnsignedParam(const std::string &name, void (CurveBiRRT::*setter)(unsigned int),
                                  unsigned int (CurveBiRRT::*getter)() const, const std::string &range);
        /** \brief Loads the library unless one is set and checks it against the space's vehicle. \throws
         * ompl::Exception */
        void loadCurveLibrary();
        /** \brief A new motion with the next creation id. */
        Motion *newMotion();
        /**
         * \brief The tree's motions in creation order: NearestNeighbors::list() follows the structure's
         * layout, which depends on its own unseeded randomness, so pictures and PlannerData would differ
         * between runs of the same seed.
         */
        static std::vector<Motion *> motionsInCreationOrder(const Tree &tree);
        Motion *addRoot(Tree &tree, const ompl::base::State *state, int tag);
        /** \brief The start roots added and the goal checked: UNKNOWN when solving may go on, else why not. */
        ompl::base::PlannerStatus startSolve(ompl::base::GoalSampleableRegion *goal);
        /** \brief Adds a goal root when due (none yet, or fewer goal samples than half the goal tree). */
        GoalRootStep addGoalRootIfDue(const ompl::base::PlannerTerminationCondition &ptc,
                                      const ompl::base::PlannerTerminationCondition &goalWait);
        /** \brief The sampling ellipse between the first start and goal roots, or its growth when the trees stall. */
        void updateSamplingEllipse();
        /**
         * \brief After the first solution (anytime mode): grow the trees until \e ptc, the improvement time or
         * the objective says stop; every join is a candidate route.
         */
        void improveSolution(const ompl::base::PlannerTerminationCondition &ptc);
        /** \brief True when the objective is satisfied by the best route. */
        bool objectiveSatisfied() const;
        /** \brief The route's cost by the objective (its arc length for the path length objective). */
        ompl::base::Cost routeCost(const std::vector<CurveSegment> &segments,
                                   const ompl::geometric::PathGeometric &path) const;
        /** \brief One iteration: sample, extend the smaller tree, connect; true when the trees are joined. */
        bool growSmallerTree();
        /** \brief The directions the trees grow in: forward, and backwards with reversing on. */
        const std::vector<bool> &directions() const;
        /**
         * \brief True when a curve from \e x of a tree tagged \e tag in direction \e backwards is solved in the
         * flipped frame (theta + pi, -kappa): the goal tree forward, the start tree backwards.
         */
        static bool flipsFrame(int tag, bool backwards) { return (tag == GOAL_TREE_TAG) != backwards; }
        /** \brief \e x's node in the frame its tree's curves in direction \e backwards are solved in. */
        static PathNode drivingFrame(int tag, bool backwards, const Motion *x);
        /** \brief The edge curve (steering curvature, driving order) of a curve solved in that frame. */
        static CubicCurvatureCurve edgeCurve(int tag, bool backwards, const CubicCurvatureCurve &solved);
        /** \brief The edge of \e m (its curve, from parent for the start tree, from m for the goal tree) as a segment.
         */
        CurveSegment edgeOf(const Motion *m) const;
        /** \brief A sample from the mixture or the ellipse (see the class description). */
        Eigen::Vector2d drawSample();
        /** \brief The mixture's centres: the nodes of start -> ... -> closest pair -> ... -> goal. */
        std::vector<Eigen::Vector2d> potentiallyShortestPath() const;
        /** \brief Extend \e near towards \e target; nullptr when no unused curve fits or the curve is invalid. */
        Motion *extend(Motion *near, const Eigen::Vector2d &target, bool backwards = false);
        /** \brief Chooses the library entry of an attempt (0, 1, ...) among the unused ones (none(): no more). */
        using EntryChoice = std::function<std::size_t(int attempt, const CurveEntrySelector::UsedEntries &used)>;
        /**
         * \brief Grow \e near in direction \e backwards with up to EXTEND_ATTEMPTS entries chosen by \e choose
         * (each marked used; a node whose choice finds none is exhausted that way); the first valid child.
         */
        Motion *growWithEntries(Motion *near, bool backwards, const EntryChoice &choose);
        /**
         * \brief A turning step: of the nodes nearest \e target, the one whose heading is nearest to \e heading,
         * grown by the table curve whose heading change brings it nearest to \e heading, in the direction
         * where that curve comes nearer (then the other); nullptr when none is valid.
         */
        Motion *turnTowards(Tree &tree, const Eigen::Vector2d &target, double heading);
        /**
         * \brief Of the nodes nearest \e target (not exhausted both ways), the one whose heading is nearest to
         * \e heading; nullptr when there is none or it is within connection_max_angle of \e heading.
         */
        Motion *nodeToTurn(Tree &tree, const Eigen::Vector2d &target, double heading);
        /**
         * \brief The curve of library entry \e entry from \e frame (near's driving frame): the table's on the
         * grid, else solved online from frame's curvature; false when that has no feasible curve.
         */
        bool extensionCurve(const PathNode &frame, std::size_t entry, bool onGrid, CubicCurvatureCurve &curve) const;
        /**
         * \brief Check the link (solved in m's driving frame) between m and o and, when valid, split it into
         * pieces shorter than the car (new start-tree nodes) and record the solution.
         */
        bool finishLink(Motion *m, Motion *o, const CubicCurvatureCurve &link, bool backwards = false);
        /** \brief The child of \e parent reached by \e curve (in the parent's driving frame) ending at \e end; nullptr
         * when invalid. */
        Motion *makeChild(Motion *parent, const CubicCurvatureCurve &curve, const PathNode &end,
                          bool backwards = false);
        /**
         * \brief True when duplicate pruning is on and a node of \e parent's tree lies within its tolerances of
         * \e end (given in the parent's driving frame, as extend() computes it: flipped for the goal tree).
         */
        bool isDuplicate(const Motion *parent, const PathNode &end, bool backwards = false);
        /** \brief True without a user's motion validator, else its verdict on the motion \e from -> \e to. */
        bool userAcceptsEdge(const Motion *from, const Motion *to) const;
        /** \brief Among the Euclidean nearest nodes, the one cheapest to drive to \e target (distance + turn). */
        Motion *nearestForward(Tree &tree, const Eigen::Vector2d &target, bool &backwards);
        void updateClosestPair(Motion *m, Tree &other);
        /** \brief The route through the link: the solution when it is the first, or (anytime) better. */
        void buildSolution(Motion *startSide, Motion *goalSide, const CubicCurvatureCurve &link, bool backwards);
        /** \brief The length the informed set is focused on: the route's length, or its cost with reversing on. */
        double informedDiameter() const;
        /** \brief Make the route the solution: ProblemDefinition, callback, best cost, informed set. */
        void recordSolution(std::vector<CurveSegment> segments,
                            const std::shared_ptr<ompl::geometric::PathGeometric> &path, ompl::base::Cost cost);
        double motionDistance(const Motion *a, const Motion *b) const;

        const CurvatureStateSpace *space_{nullptr};
        std::shared_ptr<CurveMotionValidator> validator_;
        ompl::base::MotionValidatorPtr
            userMotionValidator_; ///< the SpaceInformation's, when not a CurveMotionValidator
        std::shared_ptr<const CurveLibrary> library_;
        Tree tStart_;
        Tree tGoal_;
        ompl::RNG rng_;
        CurveBiRRTSampler sampler_;
        std::unique_ptr<CurveEntrySelector> entries_; ///< made by setup() for the library
        std::unique_ptr<TreeConnector> connector_;
        Motion query_; ///< reused for nearest-neighbour queries of a sample point

        double range_{0.0};
        double treeDistanceThreshold_{8.0};
        double mixtureProbability_{0.25};
        double mixtureSigma_{1.0};
        double eccentricity_{0.6};
        unsigned int ellipseGrowthIterations_{1000};
        unsigned int mixtureStallIterations_{0};
        double connectionRadius_{15.0};
        double connectionMaxAngle_{1.0};
        double connectionGuessFactor_{1.5};
        double duplicateDistance_{0.3};
        double duplicateAngle_{0.1};
        bool useMixture_{true};
        std::string tableFile_;
        unsigned int seed_{0};
        double improvementTime_{0.0};
        bool reverse_{false};
        ReversingCosts reversingCosts_;
        double turnProbability_{0.4};
        GuideSampler guide_;
        double guideProbability_{0.0};
        double startRootHeading_{0.0}; ///< the first start root's heading: the goal tree's turning target
        double goalRootHeading_{0.0};  ///< the first goal root's heading: the start tree's turning target
        ompl::base::OptimizationObjectivePtr objective_; ///< the ProblemDefinition's, else path length (solve())
        bool objectiveIsLength_{true};                   ///< objective_ is exactly PathLengthOptimizationObjective

        std::vector<CurveSegment> solution_;
        std::vector<CurveSegment> firstSolution_;
        Motion *closestStart_{nullptr};
        Motion *closestGoal_{nullptr};
        std::vector<std::pair<Motion *, Motion *>> links_; ///< (start side, goal side) of every solution's link

        std::atomic<unsigned long> iterations_{0};
        unsigned long lastApproach_{0}; ///< iteration at which the trees last got closer
        std::atomic<unsigned long> nodes_{0};
        unsigned long motionsCreated_{0};
        std::atomic<double> treeDistance_;
        std::atomic<double> bestCost_;
        unsigned long routes_{0};
    };
} // namespace lastmile
