#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lastmile/core/InputLimits.h"

namespace lastmile
{
    /**
     * \brief A grey-level Netpbm image (PGM), as read from a file: binary "P5" or ASCII "P2",
     * 8-bit or 16-bit (maxval up to 65535), '#' comments allowed in the header.
     */
    struct PgmImage
    {
        int width{0};
        int height{0};
        int maxval{255};
        /** \brief width * height values, row-major, TOP row first (file order). */
        std::vector<std::uint16_t> pixels;

        /** \brief Value of the pixel in column \e col of row \e rowFromTop. */
        std::uint16_t at(int col, int rowFromTop) const
        {
            return pixels[static_cast<std::size_t>(rowFromTop) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(col)];
        }
    };

    /** \brief Largest number of pixels parsePgm() accepts (the occupancy grid limit, InputLimits.h). */
    constexpr long long PGM_MAX_PIXELS = MAX_GRID_PIXELS;

    /** \brief Parse PGM file contents. \throws std::runtime_error saying what is wrong (no file name) */
    PgmImage parsePgm(const std::string &bytes);

    /** \brief Read a PGM file. \throws std::runtime_error naming the file and the reason */
    PgmImage readPgm(const std::string &path);

    /** \brief The image as PGM file contents: binary P5 or ASCII P2 (16-bit big-endian when maxval > 255). */
    std::string formatPgm(const PgmImage &image, bool binary = true);
} // namespace lastmile
