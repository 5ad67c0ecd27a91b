// Runs the built `lastmile` program (LASTMILE_BINARY) as a user would.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "lastmile/core/FileUtil.h"

namespace
{
    int run(const std::string &args)
    {
        const std::string cmd = std::string("'") + LASTMILE_BINARY + "' curves " + args + " >/dev/null 2>&1";
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

    std::filesystem::path tempDir(const char *name)
    {
        const auto p =
            std::filesystem::temp_directory_path() / ("lastmile_cli_" + std::to_string(::getpid()) + "_" + name);
        std::filesystem::remove_all(p);
        std::filesystem::create_directories(p);
        return p;
    }
} // namespace

TEST(CurvesCommand, ExportsCsvAndDrawsSvg)
{
    const auto dir = tempDir("export");
    const std::string csv = (dir / "t.csv").string(), svg = (dir / "c.svg").string(), bin = (dir / "t.bin").string();
    ASSERT_EQ(run("--export '" + csv + "' --svg '" + svg + "' --out '" + bin + "'"), 0);
    const std::string text = lastmile::readFile(csv);
    EXPECT_EQ(text.rfind("index,start_level,end_level,r,beta,kappa0,kappa_f,a,b,c,s_f,dx,dy,dtheta\n", 0), 0u);
    EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 100);
    const std::string pic = lastmile::readFile(svg);
    EXPECT_NE(pic.find("<svg"), std::string::npos);
    EXPECT_NE(pic.find("<polyline"), std::string::npos);
    EXPECT_NE(pic.find("</svg>"), std::string::npos);
    // The saved table loads back through --table.
    const std::string svg2 = (dir / "c2.svg").string();
    EXPECT_EQ(run("--table '" + bin + "' --svg '" + svg2 + "'"), 0);
    EXPECT_TRUE(std::filesystem::exists(svg2));
    std::filesystem::remove_all(dir);
}

TEST(CurvesCommand, BadInputExitsTwoWithoutOutput)
{
    const auto dir = tempDir("bad");
    EXPECT_EQ(run("--no-such-option"), 2);
    EXPECT_EQ(run("--svg"), 2); // missing value
    const std::string out = (dir / "out.csv").string();
    EXPECT_EQ(run("--vehicle '" + (dir / "missing.json").string() + "' --export '" + out + "'"), 2);
    EXPECT_FALSE(std::filesystem::exists(out));
    const std::string junk = (dir / "junk.bin").string();
    lastmile::writeFileAtomically(junk, "LMCURVES but then nothing sensible");
    EXPECT_EQ(run("--table '" + junk + "' --export '" + out + "'"), 2);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(run("--help"), 0);
    std::filesystem::remove_all(dir);
}

TEST(CurvesCommand, VehicleFromScenarioFile)
{
    const auto dir = tempDir("vehicle");
    const std::string scenario = std::string(LASTMILE_SOURCE_DIR) + "/scenarios/parking_lot.json";
    if (!std::filesystem::exists(scenario))
        GTEST_SKIP() << "no scenario file " << scenario;
    const std::string out = (dir / "t.bin").string();
    EXPECT_EQ(run("--vehicle '" + scenario + "' --out '" + out + "'"), 0);
    EXPECT_TRUE(std::filesystem::exists(out));
    std::filesystem::remove_all(dir);
}
