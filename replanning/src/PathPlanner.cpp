#include "lastmile/replanning/PathPlanner.h"

#include <chrono>
#include <ctime>
#include <exception>

#include <ompl/base/PlannerTerminationCondition.h>

namespace lastmile::replanning
{
    namespace
    {
        double threadCpuSeconds()
        {
            timespec ts{};
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
            return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
        }

        /** True once \e limit s of this thread's CPU time or WALL_TIME_CAP times it of wall time have passed. */
        ompl::base::PlannerTerminationCondition cpuTimeCondition(double limit)
        {
            const double cpu0 = threadCpuSeconds();
            const auto wall0 = std::chrono::steady_clock::now();
            return ompl::base::PlannerTerminationCondition(
                [cpu0, wall0, limit]
                {
                    return threadCpuSeconds() - cpu0 >= limit ||
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() >=
                               WALL_TIME_CAP * limit;
                });
        }
    } // namespace

    PathPlanner curveBiRRTPlanner()
    {
        return [](const PathRequest &request)
        {
            PlannedPath answer;
            try
            {
                ScenarioPlanningOptions options;
                options.seed = request.seed;
                options.shortcut = request.shortcut;
                ScenarioPlan plan = planScenario(
                    request.problem, [limit = request.timeLimit] { return cpuTimeCondition(limit); }, options);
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
} // namespace lastmile::replanning
