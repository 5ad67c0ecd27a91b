#include "PngExport.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace lastmile::viz
{
    std::string findRsvgConvert()
    {
        const char *path = std::getenv("PATH");
        std::istringstream dirs(path ? path : "");
        std::string dir;
        while (std::getline(dirs, dir, ':'))
        {
            if (dir.empty())
                continue;
            const std::string candidate = dir + "/rsvg-convert";
            if (::access(candidate.c_str(), X_OK) == 0)
                return candidate;
        }
        return "";
    }

    const char *rsvgConvertMissingMessage()
    {
        return "PNG output needs rsvg-convert, which is not installed (Debian: apt-get install librsvg2-bin, "
               "or bash scripts/install-deps.sh); the SVG pictures need no tool";
    }

    std::string convertSvgToPng(const std::string &svgPath, const std::string &pngPath)
    {
        const std::string tool = findRsvgConvert();
        if (tool.empty())
            return rsvgConvertMissingMessage();
        const std::string tmp = pngPath + ".tmp";
        // Direct exec, no shell: paths need no quoting.
        std::vector<std::string> args{tool, "--format=png", "--output=" + tmp, svgPath};
        std::vector<char *> argv;
        for (std::string &a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = 0;
        if (posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
            return "could not start " + tool;
        int status = 0;
        if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            return "rsvg-convert failed on " + svgPath;
        }
        std::error_code ec;
        std::filesystem::rename(tmp, pngPath, ec);
        if (ec)
            return "could not write " + pngPath + ": " + ec.message();
        return "";
    }
} // namespace lastmile::viz
