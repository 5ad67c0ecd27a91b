#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Commands.h"
#include "lastmile/core/Trajectory.h"

namespace fs = std::filesystem;

namespace
{
    fs::path tempDir()
    {
        fs::path d = fs::temp_directory_path() / ("lastmile_plan_cli_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }
    std::string scenario(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/" + name + ".json";
    }
} // namespace

// corridor_90, parking_lot and grid_map must be solved; disk_world is reported (see docs/planner.md).
TEST(PlanCli, ShippedScenariosWriteValidTrajectories)
{
    const fs::path dir = tempDir();
    for (const std::string name : {"corridor_90", "parking_lot", "grid_map"})
    {
        const fs::path out = dir / (name + ".csv"), svg = dir / (name + ".svg");
        const int rc =
            lastmile::cli::runPlan({scenario(name), "--out", out.string(), "--svg", svg.string(), "--time-limit", "3"});
        ASSERT_EQ(rc, 0) << name;
        const lastmile::Trajectory t = lastmile::readTrajectoryCsv(out.string());
        ASSERT_GT(t.size(), 2u);
        EXPECT_EQ(t.front().t, 0.0);
        EXPECT_EQ(t.back().v, 0.0);
        for (std::size_t i = 1; i < t.size(); ++i)
        {
            ASSERT_GT(t[i].t, t[i - 1].t);
            ASSERT_LE(t[i].t - t[i - 1].t, 0.1 + 1e-9);
            ASSERT_LE(t[i].s - t[i - 1].s, 0.1 + 1e-9);
            ASSERT_GE(t[i].s, t[i - 1].s);
        }
        EXPECT_TRUE(fs::exists(svg));
    }
    fs::remove_all(dir);
}

TEST(PlanCli, BadInputExitsTwoAndWritesNothing)
{
    const fs::path dir = tempDir();
    const fs::path bad = dir / "bad.json", out = dir / "out.csv";
    std::FILE *f = std::fopen(bad.c_str(), "w");
    std::fputs("{\"format\": \"lastmile.scenario/1\", \"bounds\": 3}", f);
    std::fclose(f);
    EXPECT_EQ(lastmile::cli::runPlan({bad.string(), "--out", out.string()}), 2);
    EXPECT_EQ(lastmile::cli::runPlan({(dir / "missing.json").string(), "--out", out.string()}), 2);
    EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90")}), 2); // no --out
    EXPECT_EQ(lastmile::cli::runPlan({scenario("corridor_90"), "--out", out.string(), "--sampling", "x"}), 2);
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}
