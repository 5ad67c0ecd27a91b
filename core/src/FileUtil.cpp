#include "lastmile/core/FileUtil.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace lastmile
{
    void writeFileAtomically(const std::string &path, const std::string &content)
    {
        const std::string tmp = path + ".tmp." + std::to_string(::getpid());
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out)
                throw std::runtime_error("cannot write '" + path + "': cannot create file");
            out.write(content.data(), static_cast<std::streamsize>(content.size()));
            out.flush();
            if (!out)
            {
                out.close();
                std::remove(tmp.c_str());
                throw std::runtime_error("cannot write '" + path + "': write failed");
            }
        }
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
        {
            std::remove(tmp.c_str());
            throw std::runtime_error("cannot write '" + path + "': rename failed");
        }
    }

    std::string readFile(const std::string &path)
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throw std::runtime_error("cannot read '" + path + "': it is a directory");
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw std::runtime_error("cannot read '" + path + "': no such file or not readable");
        std::ostringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    std::string formatRoundTrip(double value)
    {
        char buf[64];
        const auto res = std::to_chars(buf, buf + sizeof(buf), value);
        if (res.ec == std::errc())
            return std::string(buf, res.ptr);
        std::snprintf(buf, sizeof(buf), "%.17g", value);
        return buf;
    }
} // namespace lastmile
