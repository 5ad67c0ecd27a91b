#include "lastmile/core/InputLimits.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "lastmile/core/FileUtil.h"

namespace lastmile
{
    std::string ValueRange::violation(double v) const
    {
        return "must be in [" + formatRoundTrip(min) + ", " + formatRoundTrip(max) + "]" +
               (*unit ? std::string(" ") + unit : std::string()) + " (got " + formatRoundTrip(v) + ")";
    }

    InputFileError::InputFileError(Kind kind, const std::string &path, std::string reason)
        : std::runtime_error("cannot read '" + path + "': " + reason), kind_(kind), reason_(std::move(reason))
    {
    }

    std::string readInputFile(const std::string &path, std::size_t maxBytes, const char *what)
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throw InputFileError(InputFileError::Kind::IsDirectory, path, "it is a directory");
        const std::unique_ptr<std::FILE, int (*)(std::FILE *)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
        if (!file)
            throw InputFileError(InputFileError::Kind::Unreadable, path, "no such file or not readable");
        std::string bytes;
        char buffer[1 << 16];
        std::size_t n = 0;
        while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0)
        {
            if (n > maxBytes - bytes.size())
                throw InputFileError(InputFileError::Kind::TooLarge, path,
                                     "larger than " + std::to_string(maxBytes) + " bytes, the limit for a " + what);
            bytes.append(buffer, n);
        }
        if (std::ferror(file.get()))
            throw InputFileError(InputFileError::Kind::Unreadable, path, "read error");
        return bytes;
    }
} // namespace lastmile
