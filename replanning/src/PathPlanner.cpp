#include "lastmile/replanning/PathPlanner.h"

#include "lastmile/core/CpuTime.h"
#include "lastmile/replanning/ReplanningConfig.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <limits>
#include <memory>

#include <ompl/util/Console.h>

namespace lastmile::replanning
{
    namespace
    {
        /** True once \\e seconds of wall time have passed since the call. */
        std::function<bool()> wallTimeElapsed(double seconds)
        {
            const auto wall0 = std::chrono::steady_clock::now();
            return [wall0, seconds]
            { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() >= seconds; };
        }

        /** True once \\e limit s of this thread's CPU time or WALL_TIME_CAP times it of wall time have passed. */
        ompl::base::PlannerTerminationCondition cpuTimeCondition(double limit)
        {
            const double cpu0 = threadCpuSeconds();
            const std::function<bool()> capped = wallTimeElapsed(WALL_TIME_CAP * limit);
            return ompl::base::PlannerTerminationCondition([cpu0, capped, limit]
                                                           { return threadCpuSeconds() - cpu0 >= limit || capped(); });
        }

        /** True from the (checks + 1)-th evaluation on, or once the wall-time cap has passed (warned once). */
        ompl::base::PlannerTerminationCondition workCondition(unsigned long checks, double wallCap)
        {
            auto done = std::make_shared<unsigned long>(0);
            auto warned = std::make_shared<bool>(false);
            const std::function<bool()> capped = wallTimeElapsed(wallCap);
            return ompl::base::PlannerTerminationCondition(
                [done, warned, capped, checks, wallCap]
                {
                    if (*done >= checks)
                        return true;
                    ++*done;
                    if (!capped())
                        return false;
                    if (!*warned)
                        OMPL_WARN("work budget: stopped by its %g s wall-time cap after %lu of %lu checks; the "
                                  "search is not reproducible",
                                  wallCap, *done, checks);
                    *warned = true;
                    return true;
                });
        }
    } // namespace

    PlanningBudget threadCpuTimeBudget()
    {
        return [](const PathRequest &request) { return cpuTimeCondition(request.timeLimit); };
    }

    PlanningBudget workBudget(double checksPerSecond)
    {
        return [checksPerSecond](const PathRequest &request)
        {
            const double checks = std::max(1.0, std::round(request.timeLimit * checksPerSecond));
            return workCondition(static_cast<unsigned long>(checks), WORK_WALL_TIME_CAP * request.timeLimit);
        };
    }

    PathPlanner curveBiRRTPlanner(PlanningBudget budget)
    {
        return [budget = std::move(budget)](const PathRequest &request)
        {
            PlannedPath answer;
            try
            {
                ScenarioPlanningOptions options = request.firstSolution
                                                      ? ScenarioPlanningOptions::firstSolution()
                                                      : defaultQualityOptions(std::numeric_limits<double>::infinity());
                options.seed = request.seed;
                options.objective = request.objective;
                options.optimize = OPTIMIZE_REPLANNED_PATHS;
                options.improvementStop = [&budget, &request]
                {
                    PathRequest share = request;
                    share.timeLimit = request.improvementShare * request.timeLimit;
                    return budget(share);
                };
                ScenarioPlan plan = planScenario(
                    request.problem, [&budget, &request] { return budget(request); }, options);
                answer.status = plan.status;
                answer.segments = std::move(plan.segments);
            }
            catch (const std::exception &)
            {
                answer.status = ScenarioPlanStatus::NoPath; // e.g. a start pose the replan problem cannot use
            }
            return answer;
        };
    }

    PathPlanner curveBiRRTPlanner()
    {
        return curveBiRRTPlanner(threadCpuTimeBudget());
    }
} // namespace lastmile::replanning
