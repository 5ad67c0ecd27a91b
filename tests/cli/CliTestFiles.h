#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace lastmile::test
{
    /** \brief The whole file ("" when missing). */
    inline std::string slurp(const std::filesystem::path &path)
    {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    /** \brief Write \e text to \e path directly (the tests' own files, not the code under test). */
    inline void spit(const std::filesystem::path &path, const std::string &text)
    {
        std::ofstream(path, std::ios::binary) << text;
    }

    /** \brief A fresh folder for one test, removed when the test ends. */
    class TempDir
    {
    public:
        TempDir()
        {
            const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
            path_ = std::filesystem::temp_directory_path() /
                    ("lastmile_cli_" + std::string(info ? info->name() : "test") + "_" + std::to_string(::getpid()));
            std::filesystem::remove_all(path_);
            std::filesystem::create_directories(path_);
        }
        ~TempDir()
        {
            std::error_code ec;
            std::filesystem::remove_all(path_, ec);
        }
        TempDir(const TempDir &) = delete;
        TempDir &operator=(const TempDir &) = delete;

        const std::filesystem::path &path() const { return path_; }
        std::string operator/(const std::string &name) const { return (path_ / name).string(); }

        /** \brief Names in the folder, sorted. */
        std::vector<std::string> names() const
        {
            std::vector<std::string> out;
            for (const auto &e : std::filesystem::directory_iterator(path_))
                out.push_back(e.path().filename().string());
            std::sort(out.begin(), out.end());
            return out;
        }

    private:
        std::filesystem::path path_;
    };
} // namespace lastmile::test
