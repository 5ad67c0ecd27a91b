// The planner's own messages (a replan whose goal a stopped track covers, say) are part of normal
// closed-loop operation; the tests judge the results, so OMPL is silenced for the whole program.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

namespace
{
    class QuietPlanner : public ::testing::Environment
    {
    public:
        void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
    };

    [[maybe_unused]] ::testing::Environment *const quietPlanner = ::testing::AddGlobalTestEnvironment(new QuietPlanner);
} // namespace
