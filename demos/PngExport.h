#pragma once

#include <string>

namespace lastmile::viz
{
    /** \brief The rsvg-convert program on PATH (Debian package librsvg2-bin), or "" when it is not installed. */
    std::string findRsvgConvert();

    /** \brief What to tell the user when rsvg-convert is missing. */
    const char *rsvgConvertMissingMessage();

    /**
     * \brief Renders \e svgPath to \e pngPath with rsvg-convert (written to a temporary file, then
     * renamed: no half-written PNG). Returns "" on success, otherwise the reason.
     */
    std::string convertSvgToPng(const std::string &svgPath, const std::string &pngPath);
} // namespace lastmile::viz
