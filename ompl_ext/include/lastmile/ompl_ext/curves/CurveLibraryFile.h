#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "lastmile/ompl_ext/curves/CurveLibrary.h"

namespace lastmile
{
    /**
     * \brief A curve library file that cannot be used; kind() says why and what() names the file.
     *
     * File layout (little-endian): magic "LMCURVES", uint32 format version, vehicle limits (length,
     * max curvature, max curvature rate as float64), the CurveLibraryConfig (float64 and uint32
     * fields), uint64 entry count, the entries (5 uint8 grid indices then a, b, c, s_f, dx, dy,
     * dtheta as float64), and an FNV-1a 64 checksum of everything before it.
     */
    class CurveLibraryError : public std::runtime_error
    {
    public:
        enum class Kind
        {
            Unreadable,      ///< missing or unreadable file
            WrongMagic,      ///< not a curve library file
            WrongVersion,    ///< written by another format version
            Truncated,       ///< shorter than its header says
            Corrupt,         ///< checksum mismatch, trailing bytes or impossible content
            VehicleMismatch, ///< generated for other vehicle limits
            ConfigMismatch,  ///< generated with another grid
        };

        CurveLibraryError(Kind kind, const std::string &file, const std::string &reason);

        Kind kind() const { return kind_; }
        const std::string &file() const { return file_; }

    private:
        Kind kind_;
        std::string file_;
    };

    /** \brief Name of a kind ("corrupt", "vehicle mismatch", ...). */
    const char *toString(CurveLibraryError::Kind kind);

    /** \brief Current file format version. */
    constexpr unsigned CURVE_LIBRARY_FORMAT_VERSION = 1;

    /** \brief The file's checksum (FNV-1a 64) of its first \e n bytes, everything before the checksum. */
    std::uint64_t curveLibraryChecksum(const char *data, std::size_t n);

    /** \brief The file bytes of \e library. */
    std::string serializeCurveLibrary(const CurveLibrary &library);

    /** \brief Parse file bytes; \e sourceName is used in messages. \throws CurveLibraryError */
    CurveLibrary parseCurveLibrary(const std::string &bytes, const std::string &sourceName);

    /** \brief Write \e library to \e path atomically. \throws std::runtime_error naming the path */
    void saveCurveLibrary(const CurveLibrary &library, const std::string &path);

    /** \brief Load a library file whatever vehicle it was made for. \throws CurveLibraryError */
    CurveLibrary loadCurveLibrary(const std::string &path);

    /**
     * \brief Load and require it to match \e vehicle (length and limits) and \e config exactly.
     * \throws CurveLibraryError (VehicleMismatch / ConfigMismatch naming the first differing field)
     */
    CurveLibrary loadCurveLibrary(const std::string &path, const VehicleParams &vehicle,
                                  const CurveLibraryConfig &config);

    /** \brief What loadOrGenerate() did. */
    enum class CurveLibrarySource
    {
        Loaded,      ///< the file matched and was used
        Generated,   ///< the file was missing, stale (version) or mismatched: generated and written
        Regenerated, ///< the file was corrupt or truncated and the caller allowed regeneration
    };

    /**
     * \brief Load \e path if it matches \e vehicle and \e config; otherwise generate the library and
     * rewrite the file atomically. A missing, wrong-version or mismatched file is regenerated; a
     * corrupt, truncated or foreign (wrong magic) file is an error unless \e regenerateCorrupt.
     * \throws CurveLibraryError, std::runtime_error when the file cannot be written
     */
    CurveLibrary loadOrGenerate(const std::string &path, const VehicleParams &vehicle, const CurveLibraryConfig &config,
                                bool regenerateCorrupt = false, CurveLibrarySource *source = nullptr);

    /**
     * \brief The table as CSV, one row per entry, header row
     * index,start_level,end_level,r,beta,kappa0,kappa_f,a,b,c,s_f,dx,dy,dtheta (round-trip decimals).
     */
    std::string curveLibraryCsv(const CurveLibrary &library);
} // namespace lastmile
