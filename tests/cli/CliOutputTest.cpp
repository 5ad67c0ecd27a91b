// Runs the built `lastmile` program (LASTMILE_BINARY) as a user would and checks what it leaves on
// disk, standard output and standard error: outputs checked before the work, committed together,
// JSON and CSV that read back, OMPL's messages only with --verbose, one line for a failed job.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CliTestFiles.h"

namespace fs = std::filesystem;

namespace
{
    using lastmile::test::slurp;
    using lastmile::test::spit;
    using lastmile::test::TempDir;

    /** \brief What one run of the program left: exit status, standard output and standard error. */
    struct Result
    {
        int status{-1};
        std::string out, err;
    };

    /**
     * \brief Run `lastmile ARGS` in \e dir with standard output and error captured; \e inChild runs in
     * the child process just before the program replaces it (same process id as the program).
     */
    Result runLastmile(const std::vector<std::string> &args, const fs::path &dir,
                       const std::function<void()> &inChild = {})
    {
        const fs::path outFile = dir / ".stdout", errFile = dir / ".stderr";
        const pid_t pid = ::fork();
        if (pid == 0)
        {
            const int out = ::open(outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            const int err = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0 || ::chdir(dir.c_str()) != 0)
                ::_exit(127);
            if (inChild)
                inChild();
            std::vector<char *> argv{const_cast<char *>(LASTMILE_BINARY)};
            for (const std::string &a : args)
                argv.push_back(const_cast<char *>(a.c_str()));
            argv.push_back(nullptr);
            ::execv(LASTMILE_BINARY, argv.data());
            ::_exit(127);
        }
        Result r;
        int status = 0;
        if (pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status))
            r.status = WEXITSTATUS(status);
        r.out = slurp(outFile);
        r.err = slurp(errFile);
        std::error_code ec;
        fs::remove(outFile, ec);
        fs::remove(errFile, ec);
        return r;
    }

    std::string scenarioPath(const std::string &name)
    {
        return std::string(LASTMILE_SOURCE_DIR) + "/scenarios/" + name + ".json";
    }

    bool contains(const std::string &text, const std::string &part)
    {
        return text.find(part) != std::string::npos;
    }

    long lineCount(const std::string &text)
    {
        return std::count(text.begin(), text.end(), '\n');
    }

    /** \brief RFC 4180 records: fields split at commas outside quotes, "" inside quotes is one quote. */
    std::vector<std::vector<std::string>> parseCsv(const std::string &text)
    {
        std::vector<std::vector<std::string>> rows;
        std::vector<std::string> row;
        std::string field;
        bool quoted = false, any = false;
        for (std::size_t i = 0; i < text.size(); ++i)
        {
            const char c = text[i];
            if (quoted)
            {
                if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
                    field += text[++i];
                else if (c == '"')
                    quoted = false;
                else
                    field += c;
                continue;
            }
            any = true;
            if (c == '"')
                quoted = true;
            else if (c == ',')
            {
                row.push_back(field);
                field.clear();
            }
            else if (c == '\n')
            {
                row.push_back(field);
                rows.push_back(row);
                row.clear();
                field.clear();
                any = false;
            }
            else
                field += c;
        }
        if (any)
        {
            row.push_back(field);
            rows.push_back(row);
        }
        return rows;
    }

    /** \brief The column named \e name of a CSV whose every record has as many fields as its header. */
    std::vector<std::string> csvColumn(const std::string &text, const std::string &name)
    {
        const auto rows = parseCsv(text);
        EXPECT_GE(rows.size(), 2u);
        if (rows.empty())
            return {};
        const auto &header = rows.front();
        const auto at = std::find(header.begin(), header.end(), name);
        EXPECT_NE(at, header.end()) << name;
        std::vector<std::string> column;
        for (std::size_t i = 1; i < rows.size(); ++i)
        {
            EXPECT_EQ(rows[i].size(), header.size()) << "record " << i;
            if (at != header.end() && rows[i].size() == header.size())
                column.push_back(rows[i][static_cast<std::size_t>(at - header.begin())]);
        }
        return column;
    }

    /**
     * \brief A scenario no path solves: start and goal in free space on both sides of a wall across
     * the whole world.
     */
    std::string walledOffScenario()
    {
        return R"({"format": "lastmile.scenario/1", "name": "walled_off",
                   "bounds": {"xmin": 0, "ymin": 0, "xmax": 40, "ymax": 20},
                   "vehicle": {"length": 4.0, "width": 1.8, "max_curvature": 0.25, "max_curvature_rate": 0.15,
                               "max_speed": 3.0, "max_accel": 1.0},
                   "start": {"x": 5, "y": 10, "theta": 0},
                   "goal": {"x": 32, "y": 10, "theta": 0, "position_tolerance": 0.5, "heading_tolerance": 0.1},
                   "static_obstacles": [{"type": "polygon", "vertices": [[18, 0], [20, 0], [20, 20], [18, 20]]}]})";
    }
} // namespace

// An output that cannot be written stops the command before anything is written: --svg in a missing
// folder leaves an existing --out file as it was, and the message names option, path and the OS reason.
TEST(CliOutput, CurvesWithAnUnwritableSvgLeavesTheTableAsItWas)
{
    const TempDir dir;
    spit(dir.file("t.bin"), "the old table");
    const Result r = runLastmile({"curves", "--out", "t.bin", "--svg", "no_such_dir/c.svg"}, dir.path());
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(slurp(dir.file("t.bin")) == "the old table");
    EXPECT_TRUE(contains(r.err, "--svg")) << r.err;
    EXPECT_TRUE(contains(r.err, "no_such_dir/c.svg")) << r.err;
    EXPECT_TRUE(contains(r.err, "No such file or directory")) << r.err;
    // Control: the same command with a writable --svg replaces the table.
    const Result ok = runLastmile({"curves", "--out", "t.bin", "--svg", "c.svg"}, dir.path());
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_TRUE(slurp(dir.file("t.bin")).rfind("LMCURVES", 0) == 0);
    EXPECT_TRUE(fs::exists(dir.file("c.svg")));
}

// `plan --out` in a missing folder, or naming an existing directory, fails before planning: no JSON
// summary, no --svg picture, the option, the path and the OS reason on standard error.
TEST(CliOutput, PlanWithAnUnwritableOutFailsBeforePlanning)
{
    const TempDir dir;
    fs::create_directory(dir.file("a_dir"));
    for (const auto &[out, reason] :
         {std::pair<std::string, std::string>{"no_such_dir/x.csv", "No such file or directory"},
          std::pair<std::string, std::string>{"a_dir", "Is a directory"}})
    {
        const Result r = runLastmile({"plan", "--out", out, "--svg", "p.svg", "--time-limit", "1"}, dir.path());
        EXPECT_EQ(r.status, 2) << out;
        EXPECT_EQ(r.out, "") << out; // no planning, so no summary
        EXPECT_FALSE(fs::exists(dir.file("p.svg"))) << out;
        EXPECT_TRUE(contains(r.err, "--out")) << r.err;
        EXPECT_TRUE(contains(r.err, "'" + out + "'")) << r.err;
        EXPECT_TRUE(contains(r.err, reason)) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    EXPECT_TRUE(fs::is_directory(dir.file("a_dir")));
}

// A run folder write that fails half-way must not delete the files it replaced. The program used the
// temporary name FILE.tmp.PID: a directory of that name for obstacles.csv made its write fail after
// trace.csv had been replaced. Either the whole folder is the new one, or the old files are intact.
TEST(CliOutput, SimulateNeverDeletesAFileItReplaced)
{
    const TempDir dir;
    const fs::path run = fs::path(dir.path()) / "run";
    fs::create_directory(run);
    spit(run / "trace.csv", "the old trace");
    spit(run / "metrics.json", "the old metrics");
    const Result r =
        runLastmile({"simulate", scenarioPath("dynamic/cross"), "--out", "run"}, dir.path(),
                    [&run] { fs::create_directory(run / ("obstacles.csv.tmp." + std::to_string(::getpid()))); });
    if (r.status == 0)
    {
        EXPECT_EQ(slurp(run / "trace.csv").rfind("t,x,y,theta,kappa,s,v,a\n", 0), 0u);
        EXPECT_TRUE(nlohmann::json::parse(slurp(run / "metrics.json")).contains("reached_goal"));
        EXPECT_TRUE(fs::exists(run / "obstacles.csv"));
    }
    else
    {
        ASSERT_TRUE(fs::exists(run / "trace.csv")) << r.err;
        EXPECT_EQ(slurp(run / "trace.csv"), "the old trace");
        EXPECT_EQ(slurp(run / "metrics.json"), "the old metrics");
    }
}

// A scenario name with a quote, a comma and a newline reads back unchanged from metrics.json,
// summary.json (nlohmann) and the name columns of summary.csv and runs.csv (RFC 4180).
TEST(CliOutput, ScenarioNameWithQuoteCommaAndNewlineReadsBack)
{
    const TempDir dir;
    const std::string name = "cross \"quoted\", with comma\nand newline";
    nlohmann::json scenario = nlohmann::json::parse(slurp(scenarioPath("dynamic/cross")));
    scenario["name"] = name;
    spit(dir.file("named.json"), scenario.dump(2));
    const Result r = runLastmile({"simulate", "named.json", "--out", "out", "--runs", "2"}, dir.path());
    ASSERT_EQ(r.status, 0) << r.err;
    for (const std::string run : {"out/run_000/metrics.json", "out/run_001/metrics.json"})
    {
        const nlohmann::json m = nlohmann::json::parse(slurp(dir.file(run)));
        EXPECT_EQ(m.at("scenario"), name) << run;
    }
    const nlohmann::json s = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
    EXPECT_EQ(s.at("summaries").at(0).at("scenario"), name);
    EXPECT_EQ(csvColumn(slurp(dir.file("out/summary.csv")), "scenario"), std::vector<std::string>{name});
    EXPECT_EQ(csvColumn(slurp(dir.file("out/runs.csv")), "scenario"), (std::vector<std::string>{name, name}));
    EXPECT_EQ(csvColumn(slurp(dir.file("out/runs.csv")), "seed").size(), 2u);
}

// A 254-character file name is legal (NAME_MAX is 255): the temporary file must not overflow it.
// 256 characters are rejected before planning, with the OS reason.
TEST(CliOutput, PlanWritesA254CharacterFileName)
{
    const TempDir dir;
    const std::string longName = std::string(250, 'a') + ".csv";
    ASSERT_EQ(longName.size(), 254u);
    const Result r = runLastmile({"plan", "--out", longName, "--time-limit", "5"}, dir.path());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(dir.file(longName)).rfind("t,x,y,theta,kappa,s,v,a\n", 0), 0u);

    const std::string tooLong = std::string(252, 'b') + ".csv";
    const Result bad = runLastmile({"plan", "--out", tooLong, "--time-limit", "5"}, dir.path());
    EXPECT_EQ(bad.status, 2);
    EXPECT_EQ(bad.out, "");
    EXPECT_TRUE(contains(bad.err, "--out")) << bad.err;
    EXPECT_TRUE(contains(bad.err, "File name too long")) << bad.err;
}

// --seed is read as an unsigned number with a range check: 2^64 is out of range (not "negative"), -1
// is negative, 1.5 is not a whole number; 4294967295 is plan's largest seed, 2^64 - 1 simulate's.
TEST(CliOutput, SeedMessagesSayWhatIsWrong)
{
    const TempDir dir;
    struct Case
    {
        std::string command, seed, says, never;
    };
    const std::vector<Case> cases{
        {"plan", "18446744073709551616", "out of range", "negative"},
        {"plan", "4294967296", "out of range", "negative"},
        {"plan", "-1", "negative", "out of range"},
        {"plan", "1.5", "not a whole number", "negative"},
        {"plan", "abc", "not a whole number", "negative"},
        {"simulate", "18446744073709551616", "out of range", "negative"},
        {"simulate", "-1", "negative", "out of range"},
        {"simulate", "1.5", "not a whole number", "negative"},
    };
    for (const Case &c : cases)
    {
        const Result r = runLastmile({c.command, "--out", "x", "--seed", c.seed}, dir.path());
        EXPECT_EQ(r.status, 2) << c.command << " " << c.seed;
        EXPECT_TRUE(contains(r.err, "--seed")) << r.err;
        EXPECT_TRUE(contains(r.err, c.seed)) << r.err;
        EXPECT_TRUE(contains(r.err, c.says)) << c.command << " " << c.seed << ": " << r.err;
        EXPECT_FALSE(contains(r.err, c.never)) << c.command << " " << c.seed << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir.file("x")));
    }
    // Control: the largest plan seed is accepted.
    const Result ok = runLastmile({"plan", "--out", "x.csv", "--seed", "4294967295", "--time-limit", "5"}, dir.path());
    EXPECT_NE(ok.status, 2) << ok.err;
}

// OMPL's own messages (parking_lot makes OMPL warn about goal samples in collision) are not shown by
// default; with --verbose they come through lastmile's handler, without OMPL's source file and line.
TEST(CliOutput, OmplMessagesOnlyWithVerboseAndWithoutSourcePaths)
{
    const TempDir dir;
    const std::vector<std::string> plan{"plan", scenarioPath("parking_lot"), "--out", "p.csv", "--time-limit", "5"};
    const Result quiet = runLastmile(plan, dir.path());
    ASSERT_EQ(quiet.status, 0) << quiet.err;
    EXPECT_EQ(quiet.err, "");

    std::vector<std::string> verbosePlan = plan;
    verbosePlan.push_back("--verbose");
    const Result verbose = runLastmile(verbosePlan, dir.path());
    ASSERT_EQ(verbose.status, 0) << verbose.err;
    EXPECT_TRUE(contains(verbose.err, "lastmile: warning: CurveBiRRT: Skipping invalid goal state")) << verbose.err;
    EXPECT_FALSE(contains(verbose.err, ".cpp")) << verbose.err;
    EXPECT_FALSE(contains(verbose.err, " line ")) << verbose.err;
    std::istringstream lines(verbose.err);
    for (std::string line; std::getline(lines, line);)
        EXPECT_EQ(line.rfind("lastmile: ", 0), 0u) << line;
}

// A search that runs out of time exits 1 with its JSON on standard output and one human line on
// standard error.
TEST(CliOutput, TimeoutPrintsOneLineOnStandardError)
{
    const TempDir dir;
    spit(dir.file("walled.json"), walledOffScenario());
    const Result r = runLastmile({"plan", "walled.json", "--out", "w.csv", "--time-limit", "0.5"}, dir.path());
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(nlohmann::json::parse(r.out).at("status"), "timeout");
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_TRUE(contains(r.err, "lastmile plan: no path found within the time limit of 0.5 s")) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("w.csv")));
}
