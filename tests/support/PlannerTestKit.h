#pragma once

#include <memory>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/geometric/SimpleSetup.h>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::test
{
    /** \brief An empty 50 x 20 m world, start (0, 0, 0), goal (30, 0, 0); the disk world's car (rate limit 0.15). */
    inline Scenario openWorld()
    {
        Scenario sc = makeDiskWorld(1);
        sc.staticObstacles.clear();
        sc.bounds = {-10.0, -10.0, 40.0, 10.0};
        sc.start.pose = {0.0, 0.0, 0.0};
        sc.goal.pose = {30.0, 0.0, 0.0};
        return sc;
    }

    /** \brief The CurvatureStateSpace of a setup made by makeScenarioSetup(). */
    inline const CurvatureStateSpace &spaceOf(const ompl::geometric::SimpleSetup &ss)
    {
        return *std::dynamic_pointer_cast<CurvatureStateSpace>(ss.getStateSpace());
    }

    /** \brief A state at (x, y) with heading \e theta and curvature 0. */
    inline PathNode node(double x, double y, double theta = 0.0)
    {
        PathNode n;
        n.pose = {x, y, theta};
        return n;
    }

    /**
     * \brief The BVP curves through \e nodes, each split into pieces shorter than \e maxPiece, s counted
     * from 0 (a leg the solver finds no curve for is its last iterate: check the path); leg k driven
     * backwards when \e reversed[k] (all forward when \e reversed is empty).
     */
    inline std::vector<CurveSegment> curvesThrough(const CurvatureStateSpace &space, const std::vector<PathNode> &nodes,
                                                   double maxPiece, const std::vector<bool> &reversed = {})
    {
        std::vector<CurveSegment> path;
        for (std::size_t k = 0; k + 1 < nodes.size(); ++k)
        {
            PathNode from = nodes[k];
            from.reverse = k < reversed.size() && reversed[k];
            const CubicCurvatureCurve curve = from.reverse ? space.connectBackwards(from, nodes[k + 1]).curve
                                                           : space.connect(from, nodes[k + 1]).curve;
            for (const CurveSegment &piece : splitCurve(from, curve, maxPiece))
                path.push_back(piece);
        }
        double s = 0.0;
        for (CurveSegment &seg : path)
        {
            seg.start.s = s;
            s += seg.curve.length();
        }
        return path;
    }

    /** \brief A validator of the application's own that accepts no motion at all. */
    class RejectEverything : public ompl::base::MotionValidator
    {
    public:
        using ompl::base::MotionValidator::MotionValidator;
        bool checkMotion(const ompl::base::State *, const ompl::base::State *) const override { return false; }
        bool checkMotion(const ompl::base::State *, const ompl::base::State *,
                         std::pair<ompl::base::State *, double> &) const override
        {
            return false;
        }
    };
} // namespace lastmile::test
