#pragma once

#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "lastmile/core/FileUtil.h"

namespace lastmile::test
{
    /** \brief A fresh folder for one test, removed when the test ends. */
    class TempDir
    {
    public:
        TempDir()
        {
            const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
            path_ = std::filesystem::temp_directory_path() /
                    ("lastmile_core_" + std::string(info ? info->name() : "test") + "_" + std::to_string(::getpid()));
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

        std::string path() const { return path_.string(); }
        std::string file(const std::string &name) const { return (path_ / name).string(); }
        /** \brief Write \e content to \e name in this folder and return its full path. */
        std::string write(const std::string &name, const std::string &content) const
        {
            writeFileAtomically(file(name), content);
            return file(name);
        }

    private:
        std::filesystem::path path_;
    };
} // namespace lastmile::test
