#pragma once

#include <string>

namespace lastmile
{
    /**
     * \brief Write \e content to \e path via a temporary file in the same folder and a rename, so that
     * readers never see a half-written file and a failure leaves no file behind.
     * \throws std::runtime_error naming the path
     */
    void writeFileAtomically(const std::string &path, const std::string &content);

    /** \brief The whole file as a string. \throws std::runtime_error naming the path */
    std::string readFile(const std::string &path);

    /** \brief Shortest decimal text that parses back to exactly \e value ("%.17g" fallback). */
    std::string formatRoundTrip(double value);
} // namespace lastmile
