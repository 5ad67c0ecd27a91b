// The pieces behind the program's outputs, in process: OutputSet's all-or-nothing replacement (with a
// rename made to fail), the JSON and CSV text, and the OMPL message handler.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "CliTestFiles.h"
#include "OutputFormat.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/ompl_ext/OmplMessageHandler.h"

namespace fs = std::filesystem;

namespace
{
    using lastmile::test::slurp;
    using lastmile::test::spit;

    /** \brief A test's folder and the temporary files an OutputSet made in it (".lastmile-" names). */
    class TempDir : public lastmile::test::TempDir
    {
    public:
        std::vector<std::string> names() const { return lastmile::test::namesIn(path()); }
        std::vector<fs::path> temporaries() const
        {
            std::vector<fs::path> out;
            for (const auto &e : fs::directory_iterator(path()))
                if (e.path().filename().string().rfind(".lastmile-", 0) == 0)
                    out.push_back(e.path());
            return out;
        }
    };

    /** \brief Add each (file name in \e dir, option, content) to \e outputs and write its content. */
    void addAndWrite(lastmile::OutputSet &outputs, const TempDir &dir,
                     const std::vector<std::array<std::string, 3>> &files)
    {
        for (const auto &[name, option, content] : files)
            outputs.add(dir.file(name), option);
        for (const auto &[name, option, content] : files)
            outputs.write(dir.file(name), content);
    }

    /** \brief Remove the temporary file that holds \e content (making its rename fail). */
    void removeTemporaryHolding(const TempDir &dir, const std::string &content)
    {
        for (const fs::path &t : dir.temporaries())
            if (slurp(t) == content)
                fs::remove(t);
    }

    /** \brief The message of the OutputError \e f throws ("" when it throws none). */
    template <typename F>
    std::string outputErrorOf(F f)
    {
        try
        {
            f();
        }
        catch (const lastmile::OutputError &e)
        {
            return e.what();
        }
        return "";
    }
} // namespace

// Two files replaced together; the second rename fails (its temporary is gone): the first file is put
// back, so both are the old ones, and nothing of the set is left. Control: the same set commits.
TEST(OutputSet, AFailedRenamePutsBackTheFilesAlreadyReplaced)
{
    const TempDir dir;
    for (const bool breakSecond : {false, true})
    {
        spit(dir.file("a.csv"), "old a");
        spit(dir.file("b.csv"), "old b");
        std::string error;
        {
            lastmile::OutputSet outputs;
            addAndWrite(outputs, dir, {{"a.csv", "--out", "new a"}, {"b.csv", "--svg", "new b"}});
            ASSERT_EQ(dir.temporaries().size(), 2u);
            if (breakSecond)
                removeTemporaryHolding(dir, "new b");
            error = outputErrorOf([&] { outputs.commit(); });
        }
        if (breakSecond)
        {
            EXPECT_NE(error.find("--svg: cannot write '" + (dir.file("b.csv")) + "': No such file or directory"),
                      std::string::npos)
                << error;
            EXPECT_EQ(slurp(dir.file("a.csv")), "old a");
            EXPECT_EQ(slurp(dir.file("b.csv")), "old b");
        }
        else
        {
            EXPECT_EQ(error, "");
            EXPECT_EQ(slurp(dir.file("a.csv")), "new a");
            EXPECT_EQ(slurp(dir.file("b.csv")), "new b");
        }
        EXPECT_EQ(dir.names(), (std::vector<std::string>{"a.csv", "b.csv"})) << "breakSecond " << breakSecond;
    }
}

// A new file whose rename fails is removed again (the set created it); an existing one is kept.
TEST(OutputSet, AFailedRenameRemovesOnlyTheFilesItCreated)
{
    const TempDir dir;
    spit(dir.file("old.csv"), "old");
    {
        lastmile::OutputSet outputs;
        addAndWrite(
            outputs, dir,
            {{"old.csv", "--out", "replaced"}, {"new.svg", "--svg", "created"}, {"third.txt", "--export", "third"}});
        removeTemporaryHolding(dir, "third");
        EXPECT_NE(outputErrorOf([&] { outputs.commit(); }), "");
    }
    EXPECT_EQ(slurp(dir.file("old.csv")), "old");
    EXPECT_EQ(dir.names(), std::vector<std::string>{"old.csv"});
}

// An output that became a directory after add() is neither replaced nor moved aside; the others stay old.
TEST(OutputSet, AnOutputThatBecameADirectoryFailsTheCommit)
{
    const TempDir dir;
    spit(dir.file("a.csv"), "old a");
    {
        lastmile::OutputSet outputs;
        addAndWrite(outputs, dir, {{"a.csv", "--out", "new a"}, {"b.svg", "--svg", "new b"}});
        fs::create_directory(dir.file("b.svg"));
        spit(dir.file("b.svg/inside"), "someone's");
        EXPECT_EQ(outputErrorOf([&] { outputs.commit(); }),
                  "--svg: cannot replace '" + dir.file("b.svg") + "': Is a directory");
    }
    EXPECT_EQ(slurp(dir.file("a.csv")), "old a");
    EXPECT_EQ(slurp(dir.file("b.svg/inside")), "someone's");
    EXPECT_EQ(dir.names(), (std::vector<std::string>{"a.csv", "b.svg"}));
}

// A set destroyed before commit() leaves every existing file and removes the folders it created.
TEST(OutputSet, UncommittedLeavesNothing)
{
    const TempDir dir;
    spit(dir.file("kept.csv"), "kept");
    {
        lastmile::OutputSet outputs;
        outputs.addFolder(dir.file("new/deeper"), "--out");
        addAndWrite(outputs, dir, {{"kept.csv", "--out", "never"}, {"new/deeper/x.csv", "--out", "never"}});
        EXPECT_TRUE(fs::is_directory(dir.file("new/deeper")));
    }
    EXPECT_EQ(slurp(dir.file("kept.csv")), "kept");
    EXPECT_EQ(dir.names(), std::vector<std::string>{"kept.csv"});
}

// add() fails at once with the option, the path and the operating system's reason; a 255-character
// name is legal (the temporary name is short), 256 is not.
TEST(OutputSet, AddNamesOptionPathAndReason)
{
    const TempDir dir;
    fs::create_directory(dir.file("folder"));
    lastmile::OutputSet outputs;
    EXPECT_EQ(outputErrorOf([&] { outputs.add(dir.file("missing/x.csv"), "--out"); }),
              "--out: cannot write '" + (dir.file("missing/x.csv")) + "': No such file or directory");
    EXPECT_EQ(outputErrorOf([&] { outputs.add(dir.file("folder"), "--svg"); }),
              "--svg: cannot write '" + (dir.file("folder")) + "': Is a directory");
    // Renaming over a device would replace the node itself.
    EXPECT_EQ(outputErrorOf([&] { outputs.add("/dev/null", "--out"); }),
              "--out: cannot write '/dev/null': not a regular file");
    const std::string longest = dir.file(std::string(255, 'n')), tooLong = dir.file(std::string(256, 'n'));
    EXPECT_EQ(outputErrorOf([&] { outputs.add(tooLong, "--out"); }),
              "--out: cannot write '" + tooLong + "': File name too long");
    EXPECT_EQ(outputErrorOf([&] { outputs.add(longest, "--out"); }), "");
    EXPECT_NE(outputErrorOf([&] { outputs.add(dir.file("folder/../") + std::string(255, 'n'), "--svg"); })
                  .find("is also the file of --out"),
              std::string::npos);
    outputs.write(longest, "long");
    outputs.commit();
    EXPECT_EQ(slurp(longest), "long");
    EXPECT_EQ(dir.names(), (std::vector<std::string>{"folder", std::string(255, 'n')}));
}

// Floating-point numbers are written as formatRoundTrip writes them (nlohmann's own shortest form is
// not always the shortest: 289.945420266328 is its 289.94542026632797), everything else as nlohmann.
TEST(OutputFormat, JsonNumbersAreShortestRoundTripAndLayoutIsNlohmanns)
{
    ASSERT_EQ(nlohmann::ordered_json(289.945420266328).dump(), "289.94542026632797"); // the reason
    EXPECT_EQ(lastmile::dumpJson(nlohmann::ordered_json(289.945420266328)), "289.945420266328");
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> exponent(-12.0, 18.0), unit(0.0, 1.0);
    for (int i = 0; i < 20000; ++i)
    {
        const double v = std::pow(10.0, exponent(random)) * (unit(random) < 0.5 ? -1.0 : 1.0);
        const std::string text = lastmile::dumpJson(nlohmann::ordered_json(v));
        ASSERT_EQ(text, lastmile::formatRoundTrip(v));
        ASSERT_EQ(nlohmann::json::parse(text).get<double>(), v);
    }
    EXPECT_EQ(lastmile::dumpJson(lastmile::jsonNumber(std::nan(""))), "null");
    EXPECT_EQ(lastmile::dumpJson(lastmile::jsonNumber(-INFINITY)), "null");
    EXPECT_EQ(lastmile::dumpJson(nlohmann::ordered_json(100.0)), "100");

    nlohmann::ordered_json doc;
    doc["z"] = "a \"quoted\", name\nwith a newline \\ and \x01";
    doc["a"] = {1, true, nullptr};
    doc["empty"] = nlohmann::ordered_json::object();
    doc["none"] = nlohmann::ordered_json::array();
    doc["nested"]["k"] = -3;
    EXPECT_EQ(lastmile::dumpJson(doc), doc.dump());
    EXPECT_EQ(lastmile::dumpJson(doc, 2), doc.dump(2));
    EXPECT_EQ(nlohmann::ordered_json::parse(lastmile::dumpJson(doc, 2)), doc);
}

TEST(OutputFormat, CsvFieldsAreQuotedOnlyWhenNeeded)
{
    EXPECT_EQ(lastmile::csvField("cross"), "cross");
    EXPECT_EQ(lastmile::csvField(""), "");
    EXPECT_EQ(lastmile::csvField("a,b"), "\"a,b\"");
    EXPECT_EQ(lastmile::csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
    EXPECT_EQ(lastmile::csvField("two\nlines"), "\"two\nlines\"");
    EXPECT_EQ(lastmile::csvField("cr\r"), "\"cr\r\"");
}

// OMPL's macros through the handler: "lastmile: <level>: <message>", never the source file or line,
// nothing below the threshold.
TEST(OmplMessageHandler, PrintsLevelAndMessageWithoutSourceFromTheThresholdOn)
{
    std::FILE *stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    lastmile::OmplMessageHandler handler(ompl::msg::LOG_WARN, stream);
    const ompl::msg::LogLevel previous = ompl::msg::getLogLevel();
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);
    OMPL_INFORM("below the threshold %d", 1);
    OMPL_WARN("a warning %d", 2);
    OMPL_ERROR("an error");
    handler.setThreshold(ompl::msg::LOG_NONE);
    OMPL_ERROR("silenced");
    handler.setThreshold(ompl::msg::LOG_DEBUG);
    OMPL_DEBUG("debug now");
    ompl::msg::restorePreviousOutputHandler();
    ompl::msg::setLogLevel(previous);

    std::rewind(stream);
    std::string text;
    for (int c; (c = std::fgetc(stream)) != EOF;)
        text += static_cast<char>(c);
    std::fclose(stream);
    EXPECT_EQ(text, "lastmile: warning: a warning 2\nlastmile: error: an error\nlastmile: debug: debug now\n");
    EXPECT_EQ(text.find(__FILE__), std::string::npos);
}
