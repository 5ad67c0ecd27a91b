#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../core/TestTempDir.h"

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

    /** \brief Names in folder \e dir, sorted. */
    inline std::vector<std::string> namesIn(const std::filesystem::path &dir)
    {
        std::vector<std::string> out;
        for (const auto &e : std::filesystem::directory_iterator(dir))
            out.push_back(e.path().filename().string());
        std::sort(out.begin(), out.end());
        return out;
    }
} // namespace lastmile::test
