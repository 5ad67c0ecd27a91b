#include "lastmile/ompl_ext/objectives/ObjectiveFactory.h"

#include <algorithm>
#include <stdexcept>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "lastmile/ompl_ext/objectives/ClearanceObjective.h"
#include "lastmile/ompl_ext/objectives/CurvatureRateObjective.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

namespace ob = ompl::base;

namespace lastmile
{
    namespace
    {
        std::shared_ptr<const CollisionWorld> worldOf(const ob::SpaceInformationPtr &si)
        {
            const auto *checker = dynamic_cast<const FootprintValidityChecker *>(si->getStateValidityChecker().get());
            return checker ? checker->worldPtr() : nullptr;
        }

        ob::OptimizationObjectivePtr makeSmoothObjective(const ob::SpaceInformationPtr &si,
                                                         std::shared_ptr<const CollisionWorld> world,
                                                         const SmoothObjectiveWeights &weights)
        {
            if (!world)
                world = worldOf(si);
            if (!world)
                throw std::invalid_argument("objective \"smooth\": needs a CollisionWorld (none given, and the "
                                            "validity checker is not a FootprintValidityChecker)");
            auto smooth = std::make_shared<ob::MultiOptimizationObjective>(si);
            smooth->addObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si), weights.length);
            smooth->addObjective(std::make_shared<CurvatureRateObjective>(si), weights.curvatureRate);
            smooth->addObjective(std::make_shared<ClearanceObjective>(si, std::move(world), weights.clearanceMargin),
                                 weights.clearance);
            smooth->lock();
            return smooth;
        }
    } // namespace

    const std::vector<std::string> &objectiveNames()
    {
        static const std::vector<std::string> names{"length", "smooth"};
        return names;
    }

    bool isObjectiveName(const std::string &name)
    {
        return std::find(objectiveNames().begin(), objectiveNames().end(), name) != objectiveNames().end();
    }

    std::string objectiveNameList()
    {
        std::string list;
        for (const std::string &name : objectiveNames())
            list += (list.empty() ? "" : ", ") + name;
        return list;
    }

    ob::OptimizationObjectivePtr makeObjective(const std::string &name, const ob::SpaceInformationPtr &si,
                                               std::shared_ptr<const CollisionWorld> world,
                                               const SmoothObjectiveWeights &weights)
    {
        if (name == "length")
            return std::make_shared<ob::PathLengthOptimizationObjective>(si);
        if (name == "smooth")
            return makeSmoothObjective(si, std::move(world), weights);
        throw std::invalid_argument("unknown objective \"" + name + "\" (known: " + objectiveNameList() + ")");
    }
} // namespace lastmile
