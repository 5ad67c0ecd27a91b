#include "lastmile/ompl_ext/planner/CurvePathOptimizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/ceres.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        /**
         * A junction's parameters are its offsets from its state in the input: along and across its
         * heading (m), heading (rad), curvature (1/m). Their forward-difference steps are far above the
         * curve solver's 1e-8 end tolerance (the noise of a re-solved curve) and far below the scale of the
         * path's shape.
         */
        constexpr int JUNCTION_PARAMETERS = 4;
        using JunctionOffsets = std::array<double, JUNCTION_PARAMETERS>;
        constexpr JunctionOffsets DIFFERENCE_STEPS{1e-5, 1e-5, 1e-6, 1e-7};

        constexpr double DEFAULT_JUNCTION_SPACING_CAR_LENGTHS = 2.0; // 8 m for the default car

        /** A window's result is kept when it lowers J by more than this, m: rounding-level gains only churn. */
        constexpr double MIN_IMPROVEMENT = 1e-6;
        /** A rejected window result is retried this many times with its offsets halved. */
        constexpr int OFFSET_HALVINGS = 2;

        /**
         * The curvature-limit penalty starts this fraction below each limit, so that the optimum, which
         * overshoots the start by about (other gradients) / LIMIT_WEIGHT^2, stays within the limits.
         */
        constexpr double LIMIT_SLACK = 0.05;
        constexpr double LIMIT_WEIGHT = 100.0;

        /**
         * The deficit of a pose in collision beyond the margin's, m: the world gives no penetration depth
         * (clearance 0 inside), so a step into an obstacle must cost more than one to its edge.
         */
        constexpr double COLLISION_DEFICIT = 1.0;

        /** 3-point Gauss-Legendre on [-1, 1]: exact for (dkappa/ds)^2 of a cubic (degree 4). */
        const std::array<double, 3> GAUSS_NODES{-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
        constexpr std::array<double, 3> GAUSS_WEIGHTS{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

        /** \e base moved by the offsets \e q. */
        PathNode movedJunction(const PathNode &base, const double *q)
        {
            const double along = q[0], across = q[1];
            const double c = std::cos(base.pose.theta), s = std::sin(base.pose.theta);
            PathNode out = base;
            out.pose.x = base.pose.x + along * c - across * s;
            out.pose.y = base.pose.y + along * s + across * c;
            out.pose.theta = normalizeAngle(base.pose.theta + q[2]);
            out.kappa = base.kappa + q[3];
            return out;
        }

        /**
         * The curve between two junctions, when the solver finds one (\e withinLimits: and it keeps both
         * limits, exactly as the solver reports them).
         */
        bool connectingCurve(const CurvatureStateSpace &space, const PathNode &from, const PathNode &to,
                             bool withinLimits, CubicCurvatureCurve &curve)
        {
            const CurveSolverResult res = space.connect(from, to);
            if (!(withinLimits ? res.feasible() : res.converged()))
                return false;
            curve = res.curve;
            return true;
        }

        /** int (dkappa/ds)^2 ds over \e curve, exact. */
        double curvatureRateIntegral(const CubicCurvatureCurve &curve)
        {
            const double half = 0.5 * curve.length();
            double sum = 0.0;
            for (std::size_t k = 0; k < GAUSS_NODES.size(); ++k)
            {
                const double rate = curve.curvatureRateAt(half * (1.0 + GAUSS_NODES[k]));
                sum += GAUSS_WEIGHTS[k] * rate * rate;
            }
            return half * sum;
        }

        /** Intervals of the clearance samples along a curve of \e length (at most CLEARANCE_SPACING long). */
        int clearanceIntervals(double length)
        {
            return std::max(1, static_cast<int>(std::ceil(length / CurvePathOptimizer::CLEARANCE_SPACING)));
        }

        /**
         * The poses of \e curve driven from \e start at the ends of \e intervals equal intervals and their
         * trapezoid weights (summing to the length). One stepwise integration (CubicCurvatureCurve::sample()).
         */
        void clearanceSamples(const PathNode &start, const CubicCurvatureCurve &curve, int intervals,
                              std::vector<Pose2> &poses, std::vector<double> &weights)
        {
            // A spacing a hair above length / intervals: exactly \e intervals steps despite rounding.
            const std::vector<PathNode> local = curve.sample(curve.length() / intervals * (1.0 + 1e-9));
            const double ds = curve.length() / static_cast<double>(local.size() - 1);
            poses.clear();
            weights.assign(local.size(), ds);
            weights.front() = weights.back() = 0.5 * ds;
            for (const PathNode &n : local)
                poses.push_back(compose(start.pose, n.pose));
        }

        /** max(0, margin - clearance) of a pose, from the world (with a fast free test) or a function. */
        class ClearanceDeficit
        {
        public:
            ClearanceDeficit(const CollisionWorld *world, const CurvePathOptimizer::ClearanceFunction *function,
                             double margin)
                : world_(world), function_(function), margin_(margin)
            {
            }

            bool active() const { return world_ || function_; }

            double operator()(const Pose2 &pose) const
            {
                if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
                    return margin_;
                if (function_)
                    return std::max(0.0, margin_ - (*function_)(pose));
                if (!world_ || world_->isValid(pose, margin_))
                    return 0.0;
                const double clearance = world_->clearance(pose);
                return clearance > 0.0 ? margin_ - clearance : margin_ + COLLISION_DEFICIT;
            }

            /** int deficit^2 ds along \e curve from \e start, by the trapezoid rule on clearanceSamples(). */
            double integral(const PathNode &start, const CubicCurvatureCurve &curve) const
            {
                if (!active())
                    return 0.0;
                std::vector<Pose2> poses;
                std::vector<double> weights;
                clearanceSamples(start, curve, clearanceIntervals(curve.length()), poses, weights);
                double sum = 0.0;
                for (std::size_t k = 0; k < poses.size(); ++k)
                {
                    const double d = (*this)(poses[k]);
                    sum += weights[k] * d * d;
                }
                return sum;
            }

        private:
            const CollisionWorld *world_;
            const CurvePathOptimizer::ClearanceFunction *function_;
            double margin_;
        };

        /**
         * The last curves solved for one gap, by the exact offsets of both junctions: the gap's four cost
         * functions are evaluated at the same points (the point and its numeric-derivative steps), so all
         * but the first find the curve here. Ceres evaluates the problem on one thread.
         */
        class GapCurveMemo
        {
        public:
            struct Entry
            {
                std::array<double, 2 * JUNCTION_PARAMETERS> key;
                bool found;
                CubicCurvatureCurve curve;
            };

            const Entry *find(const std::array<double, 2 * JUNCTION_PARAMETERS> &key) const
            {
                for (std::size_t k = 0; k < used_; ++k)
                    if (entries_[k].key == key)
                        return &entries_[k];
                return nullptr;
            }

            void add(const Entry &entry)
            {
                entries_[next_] = entry;
                next_ = (next_ + 1) % entries_.size();
                used_ = std::max(used_, next_ == 0 ? entries_.size() : next_);
            }

        private:
            /** A point and the forward steps of both junctions' offsets, and some slack. */
            std::array<Entry, 2 * (2 * JUNCTION_PARAMETERS + 1)> entries_{};
            std::size_t next_{0};
            std::size_t used_{0};
        };

        /** The curve between the moved junctions of one window gap; the cost functors' shared step. */
        class GapCurve
        {
        public:
            GapCurve(const CurvatureStateSpace &space, const PathNode &fromBase, const PathNode &toBase)
                : space_(space), fromBase_(fromBase), toBase_(toBase), memo_(std::make_shared<GapCurveMemo>())
            {
            }

            /** The curve the solver finds, within the limits or not (CurvatureLimitCost holds them). */
            bool operator()(const double *qFrom, const double *qTo, PathNode &from, CubicCurvatureCurve &curve) const
            {
                from = movedJunction(fromBase_, qFrom);
                std::array<double, 2 * JUNCTION_PARAMETERS> key;
                std::copy(qFrom, qFrom + JUNCTION_PARAMETERS, key.begin());
                std::copy(qTo, qTo + JUNCTION_PARAMETERS, key.begin() + JUNCTION_PARAMETERS);
                if (const GapCurveMemo::Entry *hit = memo_->find(key))
                {
                    curve = hit->curve;
                    return hit->found;
                }
                const bool found = connectingCurve(space_, from, movedJunction(toBase_, qTo), false, curve);
                memo_->add({key, found, curve});
                return found;
            }

        private:
            const CurvatureStateSpace &space_;
            PathNode fromBase_, toBase_;
            std::shared_ptr<GapCurveMemo> memo_;
        };

        // The costs of one gap: residuals of the curve between its two junctions (GapCostFunction solves it).

        /** One residual sqrt(2 L): half its square is the curve's length L, m. */
        struct CurveLengthCost
        {
            bool operator()(const PathNode &, const CubicCurvatureCurve &curve, double *residual) const
            {
                residual[0] = std::sqrt(2.0 * curve.length());
                return true;
            }
        };

        /**
         * Three residuals, dkappa/ds at the Gauss-Legendre nodes: half their squares sum to
         * w_rate int (dkappa/ds)^2 ds.
         */
        struct CurvatureRateCost
        {
            double weight;

            bool operator()(const PathNode &, const CubicCurvatureCurve &curve, double *residual) const
            {
                const double half = 0.5 * curve.length();
                for (std::size_t k = 0; k < GAUSS_NODES.size(); ++k)
                    residual[k] = std::sqrt(2.0 * weight * half * GAUSS_WEIGHTS[k]) *
                                  curve.curvatureRateAt(half * (1.0 + GAUSS_NODES[k]));
                return true;
            }
        };

        /**
         * One hinge residual per clearance sample (intervals + 1 of them, fixed when the problem is built):
         * half their squares sum to w_clear int max(0, margin - clearance)^2 ds.
         */
        struct ClearanceCost
        {
            ClearanceDeficit deficit;
            double weight;
            int intervals;

            bool operator()(const PathNode &from, const CubicCurvatureCurve &curve, double *residual) const
            {
                thread_local std::vector<Pose2> poses;
                thread_local std::vector<double> weights;
                clearanceSamples(from, curve, intervals, poses, weights);
                if (poses.size() != static_cast<std::size_t>(intervals) + 1)
                    return false;
                for (std::size_t k = 0; k < poses.size(); ++k)
                    residual[k] = std::sqrt(2.0 * weight * weights[k]) * deficit(poses[k]);
                return true;
            }
        };

        /**
         * Two hinge residuals, LIMIT_WEIGHT times the relative excess of max |kappa| and max |dkappa/ds| over
         * (1 - LIMIT_SLACK) times their limits: the limits as a stiff penalty, so that a curve a numeric
         * derivative's step beyond a limit still evaluates (the kept result is checked exactly).
         */
        struct CurvatureLimitCost
        {
            VehicleParams vehicle;

            bool operator()(const PathNode &, const CubicCurvatureCurve &curve, double *residual) const
            {
                const auto excess = [](double value, double limit)
                { return std::isfinite(limit) ? std::max(0.0, value / (limit * (1.0 - LIMIT_SLACK)) - 1.0) : 0.0; };
                residual[0] = LIMIT_WEIGHT * excess(curve.maxAbsCurvature(), vehicle.maxCurvature);
                residual[1] = LIMIT_WEIGHT * excess(curve.maxAbsCurvatureRate(), vehicle.maxCurvatureRate);
                return true;
            }
        };

        /**
         * A gap's cost as a Ceres CostFunction: \e Cost (one of the costs above) of the gap's curve, and its
         * Jacobian by forward differences through the curve solve with DIFFERENCE_STEPS. A step whose curve the solver
         * does not find is taken backwards instead, and a column neither way finds is 0, so an evaluation at a point
         * whose curve exists always succeeds (a failed Jacobian would end Ceres' solve).
         */
        template <class Cost>
        class GapCostFunction : public ceres::CostFunction
        {
        public:
            GapCostFunction(GapCurve gap, Cost cost, int residuals) : gap_(std::move(gap)), cost_(std::move(cost))
            {
                set_num_residuals(residuals);
                mutable_parameter_block_sizes()->assign(2, JUNCTION_PARAMETERS);
            }

            bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override
            {
                if (!costAt(parameters[0], parameters[1], residuals))
                    return false;
                if (!jacobians)
                    return true;
                const int n = num_residuals();
                std::vector<double> shifted(static_cast<std::size_t>(n));
                for (int block = 0; block < 2; ++block)
                {
                    if (!jacobians[block])
                        continue;
                    JunctionOffsets q;
                    std::copy(parameters[block], parameters[block] + JUNCTION_PARAMETERS, q.begin());
                    const double *from = block == 0 ? q.data() : parameters[0];
                    const double *to = block == 1 ? q.data() : parameters[1];
                    for (int j = 0; j < JUNCTION_PARAMETERS; ++j)
                    {
                        double step = DIFFERENCE_STEPS[static_cast<std::size_t>(j)];
                        const double original = q[static_cast<std::size_t>(j)];
                        q[static_cast<std::size_t>(j)] = original + step;
                        bool found = costAt(from, to, shifted.data());
                        if (!found)
                        {
                            step = -step;
                            q[static_cast<std::size_t>(j)] = original + step;
                            found = costAt(from, to, shifted.data());
                        }
                        q[static_cast<std::size_t>(j)] = original;
                        for (int i = 0; i < n; ++i)
                            jacobians[block][i * JUNCTION_PARAMETERS + j] =
                                found ? (shifted[static_cast<std::size_t>(i)] - residuals[i]) / step : 0.0;
                    }
                }
                return true;
            }

        private:
            /** The cost at junction offsets (\e qFrom, \e qTo); false when the solver finds no curve. */
            bool costAt(const double *qFrom, const double *qTo, double *residual) const
            {
                PathNode from;
                CubicCurvatureCurve curve;
                return gap_(qFrom, qTo, from, curve) && cost_(from, curve, residual);
            }

            GapCurve gap_;
            Cost cost_;
        };

        template <class Cost>
        ceres::CostFunction *gapCost(const GapCurve &gap, Cost cost, int residuals)
        {
            return new GapCostFunction<Cost>(gap, std::move(cost), residuals);
        }

        /** What a window's problem is made of. */
        struct WindowCosts
        {
            const CurvatureStateSpace &space;
            ClearanceDeficit deficit;
            double curvatureRateWeight;
            double clearanceWeight;
        };

        /** The offset of a junction's curvature among its parameters. */
        constexpr int CURVATURE_PARAMETER = 3;

        /**
         * The Ceres problem of one window: a parameter block per junction (the first constant, the last
         * constant or, with \e lastCurvatureFree, only its pose constant) and per gap its length,
         * curvature-limit, curvature-rate and clearance costs. No parameter bounds: the junction curvatures
         * are curve ends, held by CurvatureLimitCost, and bounds would make Ceres line-search every step.
         * False when a gap has no feasible curve to start from.
         */
        bool buildWindowProblem(const std::vector<PathNode> &junctions, const WindowCosts &costs,
                                bool lastCurvatureFree, std::vector<JunctionOffsets> &offsets, ceres::Problem &problem)
        {
            offsets.assign(junctions.size(), JunctionOffsets{0.0, 0.0, 0.0, 0.0});
            for (std::size_t k = 0; k < junctions.size(); ++k)
            {
                const bool last = k + 1 == junctions.size();
                if (last && lastCurvatureFree)
                    problem.AddParameterBlock(offsets[k].data(), JUNCTION_PARAMETERS,
                                              new ceres::SubsetManifold(JUNCTION_PARAMETERS, {0, 1, 2}));
                else
                    problem.AddParameterBlock(offsets[k].data(), JUNCTION_PARAMETERS);
                if (k == 0 || (last && !lastCurvatureFree))
                    problem.SetParameterBlockConstant(offsets[k].data());
            }
            for (std::size_t k = 0; k + 1 < junctions.size(); ++k)
            {
                CubicCurvatureCurve initial;
                if (!connectingCurve(costs.space, junctions[k], junctions[k + 1], false, initial))
                    return false;
                const GapCurve gap(costs.space, junctions[k], junctions[k + 1]);
                double *a = offsets[k].data(), *b = offsets[k + 1].data();
                problem.AddResidualBlock(gapCost(gap, CurveLengthCost{}, 1), nullptr, a, b);
                problem.AddResidualBlock(gapCost(gap, CurvatureLimitCost{costs.space.vehicle()}, 2), nullptr, a, b);
                if (costs.curvatureRateWeight > 0.0)
                    problem.AddResidualBlock(gapCost(gap, CurvatureRateCost{costs.curvatureRateWeight}, 3), nullptr, a,
                                             b);
                if (costs.clearanceWeight > 0.0 && costs.deficit.active())
                {
                    const int intervals = clearanceIntervals(initial.length());
                    problem.AddResidualBlock(
                        gapCost(gap, ClearanceCost{costs.deficit, costs.clearanceWeight, intervals}, intervals + 1),
                        nullptr, a, b);
                }
            }
            return true;
        }

        /** Keeps a copy of every accepted iterate and stops the solve when the termination condition fires. */
        class IterateKeeper : public ceres::IterationCallback
        {
        public:
            IterateKeeper(const std::vector<JunctionOffsets> &offsets, const ob::PlannerTerminationCondition &ptc)
                : offsets_(offsets), kept_(offsets), ptc_(ptc)
            {
            }

            ceres::CallbackReturnType operator()(const ceres::IterationSummary &summary) override
            {
                if (summary.step_is_successful)
                    kept_ = offsets_;
                if (ptc_())
                {
                    stopped_ = true;
                    return ceres::SOLVER_ABORT;
                }
                return ceres::SOLVER_CONTINUE;
            }

            /** The last accepted iterate (every gap's curve found there). */
            const std::vector<JunctionOffsets> &kept() const { return kept_; }
            bool stopped() const { return stopped_; }

        private:
            const std::vector<JunctionOffsets> &offsets_;
            std::vector<JunctionOffsets> kept_;
            const ob::PlannerTerminationCondition &ptc_;
            bool stopped_{false};
        };

        /** The interior junctions moved by \e offsets, the last one's curvature too (its pose, and the first
            junction, kept exactly). */
        std::vector<PathNode> movedJunctions(const std::vector<PathNode> &bases,
                                             const std::vector<JunctionOffsets> &offsets)
        {
            std::vector<PathNode> out = bases;
            for (std::size_t k = 1; k + 1 < bases.size(); ++k)
                out[k] = movedJunction(bases[k], offsets[k].data());
            out.back().kappa = bases.back().kappa + offsets.back()[CURVATURE_PARAMETER];
            return out;
        }

        /**
         * \e bases moved the fraction \e f of the way to \e solved: the interior junctions and the last
         * junction's curvature (\e solved's last pose is its base's).
         */
        std::vector<PathNode> partWay(const std::vector<PathNode> &bases, const std::vector<PathNode> &solved, double f)
        {
            std::vector<PathNode> out = solved;
            for (std::size_t k = 1; k < bases.size(); ++k)
            {
                if (k + 1 < bases.size())
                {
                    out[k].pose.x = bases[k].pose.x + f * (solved[k].pose.x - bases[k].pose.x);
                    out[k].pose.y = bases[k].pose.y + f * (solved[k].pose.y - bases[k].pose.y);
                    out[k].pose.theta = normalizeAngle(bases[k].pose.theta +
                                                       f * angleDifference(solved[k].pose.theta, bases[k].pose.theta));
                }
                out[k].kappa = bases[k].kappa + f * (solved[k].kappa - bases[k].kappa);
            }
            return out;
        }

        /** True when \e next is the continuation of \e curve's polynomial (pieces of one split curve). */
        bool continues(const CubicCurvatureCurve &curve, const CubicCurvatureCurve &next)
        {
            const CubicCurvatureCurve extended(curve.kappa0(), curve.a(), curve.b(), curve.c(),
                                               curve.length() + next.length());
            const CubicCurvatureCurve tail = extended.subCurve(curve.length(), extended.length());
            const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); };
            return close(tail.kappa0(), next.kappa0()) && close(tail.a(), next.a()) && close(tail.b(), next.b()) &&
                   close(tail.c(), next.c());
        }
    } // namespace

    CurvePathOptimizer::CurvePathOptimizer(const ob::SpaceInformationPtr &si)
        : si_(si), space_(requireCurvatureSpace(si, "CurvePathOptimizer")), validation_(si)
    {
        maxPieceLength_ = MAX_EDGE_CAR_FRACTION * space_->vehicle().length; // as CurveBiRRT's edges
        maxJunctionSpacing_ = DEFAULT_JUNCTION_SPACING_CAR_LENGTHS * space_->vehicle().length;
    }

    void CurvePathOptimizer::setClearanceMargin(double margin)
    {
        if (!std::isfinite(margin) || margin < 0.0)
            throw ompl::Exception("CurvePathOptimizer", "clearance margin must be a finite number >= 0");
        clearanceMargin_ = margin;
    }

    void CurvePathOptimizer::setClearanceWeight(double weight)
    {
        if (!std::isfinite(weight) || weight < 0.0)
            throw ompl::Exception("CurvePathOptimizer", "clearance weight must be a finite number >= 0");
        clearanceWeight_ = weight;
    }

    void CurvePathOptimizer::setCurvatureRateWeight(double weight)
    {
        if (!std::isfinite(weight) || weight < 0.0)
            throw ompl::Exception("CurvePathOptimizer", "curvature-rate weight must be a finite number >= 0");
        curvatureRateWeight_ = weight;
    }

    void CurvePathOptimizer::setMaxIterations(unsigned int iterations)
    {
        maxIterations_ = iterations;
    }

    void CurvePathOptimizer::setWindowJunctions(unsigned int junctions)
    {
        if (junctions == 0)
            throw ompl::Exception("CurvePathOptimizer", "a window needs at least one free junction");
        windowJunctions_ = junctions;
    }

    void CurvePathOptimizer::setMaxJunctionSpacing(double length)
    {
        if (!std::isfinite(length) || !(length > 0.0))
            throw ompl::Exception("CurvePathOptimizer", "max junction spacing must be a positive finite number");
        maxJunctionSpacing_ = length;
    }

    void CurvePathOptimizer::setMaxPieceLength(double length)
    {
        if (!std::isfinite(length) || !(length > 0.0))
            throw ompl::Exception("CurvePathOptimizer", "max piece length must be a positive finite number");
        maxPieceLength_ = length;
    }

    double CurvePathOptimizer::objective(const std::vector<CurveSegment> &path) const
    {
        const ClearanceDeficit deficit(validation_.curveValidator()->world(),
                                       clearanceFunction_ ? &clearanceFunction_ : nullptr, clearanceMargin_);
        double j = 0.0;
        for (const CurveSegment &seg : path)
            j += seg.curve.length() + curvatureRateWeight_ * curvatureRateIntegral(seg.curve) +
                 clearanceWeight_ * deficit.integral(seg.start, seg.curve);
        return j;
    }

    std::vector<CurveSegment> CurvePathOptimizer::optimize(const std::vector<CurveSegment> &path,
                                                           const ob::PlannerTerminationCondition &ptc) const
    {
        if (path.empty() || ptc())
            return path;
        JunctionPath current = junctionPath(path);
        const std::size_t last = current.junctions.size() - 1;
        if (last < 2)
            return path;
        bool improved = true;
        for (unsigned int pass = 0; pass < passes_ && improved; ++pass)
            if (!sweep(current, ptc, improved))
                break;
        std::vector<CurveSegment> out = joined(current, path.front().start.s);
        if (!validation_.pathValid(out))
        {
            OMPL_WARN("CurvePathOptimizer: the optimised path fails validation; the input is kept");
            return path;
        }
        if (!(objective(out) <= objective(path)))
            return path;
        return out;
    }

    CurvePathOptimizer::JunctionPath CurvePathOptimizer::junctionPath(const std::vector<CurveSegment> &path) const
    {
        JunctionPath out;
        double gapLength = 0.0;
        for (std::size_t i = 0; i < path.size(); ++i)
        {
            if (i == 0 || !continues(path[i - 1].curve, path[i].curve) ||
                gapLength + path[i].curve.length() > maxJunctionSpacing_)
            {
                out.junctions.push_back(path[i].start);
                out.gaps.emplace_back();
                gapLength = 0.0;
            }
            gapLength += path[i].curve.length();
            out.gaps.back().push_back(path[i]);
        }
        out.junctions.push_back(path.back().end());
        return out;
    }

    std::vector<CurveSegment> CurvePathOptimizer::joined(const JunctionPath &path, double s0)
    {
        std::vector<CurveSegment> out;
        double s = s0;
        for (const std::vector<CurveSegment> &gap : path.gaps)
            for (CurveSegment seg : gap)
            {
                seg.start.s = s;
                s += seg.curve.length();
                out.push_back(seg);
            }
        return out;
    }

    bool CurvePathOptimizer::sweep(JunctionPath &path, const ob::PlannerTerminationCondition &ptc, bool &improved) const
    {
        improved = false;
        const std::size_t last = path.junctions.size() - 1;
        const std::size_t step = std::max<std::size_t>(1, windowJunctions_ / 2);
        for (std::size_t first = 0;; first += step)
        {
            const std::size_t end = std::min<std::size_t>(first + windowJunctions_ + 1, last);
            bool better = false;
            const bool endFree = freeEndCurvature_ && end == last;
            if (!optimizeWindow(path, first, end, endFree, ptc, better))
                return false;
            // A free end curvature the checks reject (the hook may be what keeps the car clear): the end kept.
            if (endFree && !better && !optimizeWindow(path, first, end, false, ptc, better))
                return false;
            improved = improved || better;
            if (end == last)
                return true;
        }
    }

    bool CurvePathOptimizer::optimizeWindow(JunctionPath &path, std::size_t first, std::size_t last,
                                            bool lastCurvatureFree, const ob::PlannerTerminationCondition &ptc,
                                            bool &improved) const
    {
        improved = false;
        const std::vector<PathNode> bases(path.junctions.begin() + first, path.junctions.begin() + last + 1);
        std::vector<PathNode> solved = bases;
        if (!solveWindow(solved, lastCurvatureFree, ptc))
            return false;
        const std::vector<std::vector<CurveSegment>> before(path.gaps.begin() + first, path.gaps.begin() + last);
        const double jBefore = gapsObjective(before);
        // The solved junctions, else the way there halved (a step the final checks reject may have a valid start).
        std::vector<std::vector<CurveSegment>> gaps;
        for (int halving = 0; halving <= OFFSET_HALVINGS && !ptc(); ++halving)
        {
            const std::vector<PathNode> candidate = partWay(bases, solved, std::ldexp(1.0, -halving));
            if (validGaps(candidate, gaps) && gapsObjective(gaps) < jBefore - MIN_IMPROVEMENT)
            {
                std::copy(candidate.begin() + 1, candidate.end(), path.junctions.begin() + first + 1);
                std::move(gaps.begin(), gaps.end(), path.gaps.begin() + first);
                improved = true;
                return true;
            }
        }
        return !ptc();
    }

    bool CurvePathOptimizer::solveWindow(std::vector<PathNode> &junctions, bool lastCurvatureFree,
                                         const ob::PlannerTerminationCondition &ptc) const
    {
        const WindowCosts costs{*space_,
                                ClearanceDeficit(validation_.curveValidator()->world(),
                                                 clearanceFunction_ ? &clearanceFunction_ : nullptr, clearanceMargin_),
                                curvatureRateWeight_, clearanceWeight_};
        std::vector<JunctionOffsets> offsets;
        ceres::Problem problem;
        if (!buildWindowProblem(junctions, costs, lastCurvatureFree, offsets, problem))
            return true; // nothing to start from: the window stays

        IterateKeeper keeper(offsets, ptc);
        ceres::Solver::Options options;
        options.max_num_iterations = static_cast<int>(maxIterations_);
        options.linear_solver_type = ceres::DENSE_QR;
        options.logging_type = ceres::SILENT;
        options.update_state_every_iteration = true;
        options.callbacks.push_back(&keeper);
        ceres::Solver::Summary summary;
        ceres::Solve(options, &problem, &summary);
        if (keeper.stopped())
            return false;
        junctions = movedJunctions(junctions, summary.IsSolutionUsable() ? offsets : keeper.kept());
        return true;
    }

    bool CurvePathOptimizer::validGaps(const std::vector<PathNode> &junctions,
                                       std::vector<std::vector<CurveSegment>> &gaps) const
    {
        gaps.clear();
        for (std::size_t k = 0; k + 1 < junctions.size(); ++k)
        {
            CubicCurvatureCurve curve;
            if (!connectingCurve(*space_, junctions[k], junctions[k + 1], true, curve) ||
                !validation_.curveValid(junctions[k], curve))
                return false;
            gaps.push_back(splitCurve(junctions[k], curve, maxPieceLength_));
            if (!validation_.piecesValid(gaps.back(), junctions[k + 1]))
                return false;
        }
        return true;
    }

    double CurvePathOptimizer::gapsObjective(const std::vector<std::vector<CurveSegment>> &gaps) const
    {
        double j = 0.0;
        for (const std::vector<CurveSegment> &gap : gaps)
            j += objective(gap);
        return j;
    }
} // namespace lastmile
