#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "lastmile/core/FileUtil.h"
#include "lastmile/core/InputLimits.h"

namespace lastmile
{
    namespace
    {
        constexpr char MAGIC[8] = {'L', 'M', 'C', 'U', 'R', 'V', 'E', 'S'};
        constexpr std::size_t ENTRY_BYTES = 5 + 7 * 8;
        // magic, version, 3 vehicle float64, config: 5 float64 + 4 uint32 counts + 1 reserved uint32, entry count.
        constexpr std::size_t HEADER_BYTES = 8 + 4 + 3 * 8 + (5 * 8 + 5 * 4) + 8;
        constexpr std::size_t CHECKSUM_BYTES = 8;

        class Writer
        {
        public:
            void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
            void u32(std::uint32_t v)
            {
                for (int i = 0; i < 4; ++i)
                    u8(static_cast<std::uint8_t>(v >> (8 * i)));
            }
            void u64(std::uint64_t v)
            {
                for (int i = 0; i < 8; ++i)
                    u8(static_cast<std::uint8_t>(v >> (8 * i)));
            }
            void f64(double v)
            {
                std::uint64_t bits;
                std::memcpy(&bits, &v, sizeof bits);
                u64(bits);
            }
            void raw(const char *p, std::size_t n) { out_.append(p, n); }
            std::string &str() { return out_; }

        private:
            std::string out_;
        };

        class Reader
        {
        public:
            Reader(const std::string &bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
            std::uint8_t u8() { return static_cast<std::uint8_t>(bytes_[pos_++]); }
            std::uint32_t u32()
            {
                std::uint32_t v = 0;
                for (int i = 0; i < 4; ++i)
                    v |= static_cast<std::uint32_t>(u8()) << (8 * i);
                return v;
            }
            std::uint64_t u64()
            {
                std::uint64_t v = 0;
                for (int i = 0; i < 8; ++i)
                    v |= static_cast<std::uint64_t>(u8()) << (8 * i);
                return v;
            }
            double f64()
            {
                const std::uint64_t bits = u64();
                double v;
                std::memcpy(&v, &bits, sizeof v);
                return v;
            }

        private:
            const std::string &bytes_;
            std::size_t pos_;
        };

        std::string describe(double v)
        {
            return formatRoundTrip(v);
        }

        /** Relative and absolute slack of the limit checks, as the curve solver allows when it keeps a curve. */
        constexpr double LIMIT_SLACK = 1e-9;
        /** Largest difference between an entry's stored end pose and its curve's, m and rad. */
        constexpr double END_POSE_TOLERANCE = 1e-9;
        /** Most cells (levels * rings * azimuths) of a table's index (the default grid: 405). */
        constexpr double MAX_INDEX_CELLS = 1e5;

        bool withinLimit(double value, double limit)
        {
            return value <= limit * (1.0 + LIMIT_SLACK) + LIMIT_SLACK;
        }

        /** The vehicle and grid of a table must be ones lastmile plans with (docs/formats.md, "Input limits"). */
        void checkTableLimits(const VehicleParams &v, const CurveLibraryConfig &c, const std::string &name)
        {
            using Kind = CurveLibraryError::Kind;
            const auto check = [&](const char *field, double value, const ValueRange &range)
            {
                if (!range.contains(value))
                    throw CurveLibraryError(Kind::Corrupt, name, std::string(field) + " " + range.violation(value));
            };
            check("vehicle length", v.length, VEHICLE_LENGTH_RANGE);
            check("vehicle max_curvature", v.maxCurvature, MAX_CURVATURE_RANGE);
            if (!std::isinf(v.maxCurvatureRate))
                check("vehicle max_curvature_rate", v.maxCurvatureRate, MAX_CURVATURE_RATE_RANGE);
            check("config maxLength", c.maxLength, VEHICLE_LENGTH_RANGE);
            const double cells = static_cast<double>(c.curvatureLevelCount) * c.radiusCount * c.azimuthCount;
            if (cells > MAX_INDEX_CELLS)
                throw CurveLibraryError(Kind::Corrupt, name,
                                        "grid too large to index (" + std::to_string(c.curvatureLevelCount) +
                                            " levels x " + std::to_string(c.radiusCount) + " rings x " +
                                            std::to_string(c.azimuthCount) + " azimuths)");
        }

        /** Every entry must be a curve the table's own limits allow, ending where the entry says. */
        void checkEntries(const CurveLibrary &lib, const std::string &name)
        {
            const VehicleParams &v = lib.vehicle();
            const double maxLength = lib.config().maxLength;
            for (std::size_t i = 0; i < lib.size(); ++i)
            {
                const CurveEntry &e = lib.entry(i);
                const auto fail = [&](const std::string &reason) {
                    throw CurveLibraryError(CurveLibraryError::Kind::Corrupt, name,
                                            "entry " + std::to_string(i) + ": " + reason);
                };
                if (!(e.sf < maxLength))
                    fail("length " + describe(e.sf) + " m is not below the table's maxLength " + describe(maxLength) +
                         " m");
                const CubicCurvatureCurve curve = e.curve();
                if (!withinLimit(curve.maxAbsCurvature(), v.maxCurvature))
                    fail("curvature reaches " + describe(curve.maxAbsCurvature()) + " 1/m, above the table's " +
                         describe(v.maxCurvature));
                if (!withinLimit(curve.maxAbsCurvatureRate(), v.maxCurvatureRate))
                    fail("curvature rate reaches " + describe(curve.maxAbsCurvatureRate()) +
                         " 1/m^2, above the table's " + describe(v.maxCurvatureRate));
                const Pose2 end = curve.endPose();
                if (!(std::abs(end.x - e.dx) <= END_POSE_TOLERANCE && std::abs(end.y - e.dy) <= END_POSE_TOLERANCE &&
                      std::abs(end.theta - e.dtheta) <= END_POSE_TOLERANCE))
                    fail("the stored end pose is not where the curve ends");
            }
        }
    } // namespace

    std::uint64_t curveLibraryChecksum(const char *data, std::size_t n)
    {
        std::uint64_t h = 14695981039346656037ull;
        for (std::size_t i = 0; i < n; ++i)
        {
            h ^= static_cast<unsigned char>(data[i]);
            h *= 1099511628211ull;
        }
        return h;
    }

    CurveLibraryError::CurveLibraryError(Kind kind, const std::string &file, const std::string &reason)
        : std::runtime_error("curve library '" + file + "': " + toString(kind) + ": " + reason), kind_(kind),
          file_(file)
    {
    }

    const char *toString(CurveLibraryError::Kind kind)
    {
        switch (kind)
        {
        case CurveLibraryError::Kind::Unreadable:
            return "unreadable";
        case CurveLibraryError::Kind::WrongMagic:
            return "not a curve library file";
        case CurveLibraryError::Kind::WrongVersion:
            return "wrong format version";
        case CurveLibraryError::Kind::Truncated:
            return "truncated";
        case CurveLibraryError::Kind::Corrupt:
            return "corrupt";
        case CurveLibraryError::Kind::VehicleMismatch:
            return "vehicle mismatch";
        case CurveLibraryError::Kind::ConfigMismatch:
            return "config mismatch";
        }
        return "unknown";
    }

    std::string serializeCurveLibrary(const CurveLibrary &library)
    {
        Writer w;
        w.raw(MAGIC, sizeof MAGIC);
        w.u32(CURVE_LIBRARY_FORMAT_VERSION);
        const VehicleParams &v = library.vehicle();
        w.f64(v.length);
        w.f64(v.maxCurvature);
        w.f64(v.maxCurvatureRate);
        const CurveLibraryConfig &c = library.config();
        w.f64(c.minRadius);
        w.f64(c.maxRadius);
        w.f64(c.headingSpread);
        w.f64(c.curvatureChangeMargin);
        w.f64(c.maxLength);
        w.u32(static_cast<std::uint32_t>(c.radiusCount));
        w.u32(static_cast<std::uint32_t>(c.azimuthCount));
        w.u32(static_cast<std::uint32_t>(c.headingCount));
        w.u32(static_cast<std::uint32_t>(c.curvatureLevelCount));
        w.u32(0); // reserved
        w.u64(library.size());
        w.str().reserve(HEADER_BYTES + library.size() * ENTRY_BYTES + CHECKSUM_BYTES);
        for (const CurveEntry &e : library.entries())
        {
            w.u8(e.startLevel);
            w.u8(e.endLevel);
            w.u8(e.radiusIndex);
            w.u8(e.azimuthIndex);
            w.u8(e.headingIndex);
            for (double x : {e.a, e.b, e.c, e.sf, e.dx, e.dy, e.dtheta})
                w.f64(x);
        }
        w.u64(curveLibraryChecksum(w.str().data(), w.str().size()));
        return std::move(w.str());
    }

    CurveLibrary parseCurveLibrary(const std::string &bytes, const std::string &name)
    {
        using Kind = CurveLibraryError::Kind;
        if (bytes.size() < sizeof MAGIC || std::memcmp(bytes.data(), MAGIC, sizeof MAGIC) != 0)
        {
            if (bytes.size() < sizeof MAGIC && std::memcmp(bytes.data(), MAGIC, bytes.size()) == 0)
                throw CurveLibraryError(Kind::Truncated, name, "only " + std::to_string(bytes.size()) + " bytes");
            throw CurveLibraryError(Kind::WrongMagic, name, "the file does not start with 'LMCURVES'");
        }
        if (bytes.size() < HEADER_BYTES)
            throw CurveLibraryError(Kind::Truncated, name,
                                    "header needs " + std::to_string(HEADER_BYTES) + " bytes, file has " +
                                        std::to_string(bytes.size()));
        Reader r(bytes, sizeof MAGIC);
        const std::uint32_t version = r.u32();
        if (version != CURVE_LIBRARY_FORMAT_VERSION)
            throw CurveLibraryError(Kind::WrongVersion, name,
                                    "format version " + std::to_string(version) + ", this build reads version " +
                                        std::to_string(CURVE_LIBRARY_FORMAT_VERSION));
        VehicleParams v;
        v.length = r.f64();
        v.maxCurvature = r.f64();
        v.maxCurvatureRate = r.f64();
        CurveLibraryConfig c;
        c.minRadius = r.f64();
        c.maxRadius = r.f64();
        c.headingSpread = r.f64();
        c.curvatureChangeMargin = r.f64();
        c.maxLength = r.f64();
        const std::uint32_t counts[4] = {r.u32(), r.u32(), r.u32(), r.u32()};
        r.u32(); // reserved
        const std::uint64_t n = r.u64();
        if (n > (bytes.size() - HEADER_BYTES) / ENTRY_BYTES + 1)
            throw CurveLibraryError(Kind::Truncated, name,
                                    "header announces " + std::to_string(n) + " entries, file has " +
                                        std::to_string(bytes.size()) + " bytes");
        const std::size_t expected = HEADER_BYTES + static_cast<std::size_t>(n) * ENTRY_BYTES + CHECKSUM_BYTES;
        if (bytes.size() < expected)
            throw CurveLibraryError(Kind::Truncated, name,
                                    "expected " + std::to_string(expected) + " bytes, file has " +
                                        std::to_string(bytes.size()));
        if (bytes.size() > expected)
            throw CurveLibraryError(Kind::Corrupt, name,
                                    std::to_string(bytes.size() - expected) + " unexpected bytes after the checksum");
        const std::uint64_t stored = Reader(bytes, expected - CHECKSUM_BYTES).u64();
        if (stored != curveLibraryChecksum(bytes.data(), expected - CHECKSUM_BYTES))
            throw CurveLibraryError(Kind::Corrupt, name, "checksum mismatch (the file was damaged)");
        for (std::uint32_t count : counts)
            if (count > 255)
                throw CurveLibraryError(Kind::Corrupt, name, "grid count out of range");
        c.radiusCount = static_cast<int>(counts[0]);
        c.azimuthCount = static_cast<int>(counts[1]);
        c.headingCount = static_cast<int>(counts[2]);
        c.curvatureLevelCount = static_cast<int>(counts[3]);

        checkTableLimits(v, c, name);
        std::vector<CurveEntry> entries(static_cast<std::size_t>(n));
        Reader er(bytes, HEADER_BYTES);
        for (CurveEntry &e : entries)
        {
            e.startLevel = er.u8();
            e.endLevel = er.u8();
            e.radiusIndex = er.u8();
            e.azimuthIndex = er.u8();
            e.headingIndex = er.u8();
            e.a = er.f64();
            e.b = er.f64();
            e.c = er.f64();
            e.sf = er.f64();
            e.dx = er.f64();
            e.dy = er.f64();
            e.dtheta = er.f64();
        }
        try
        {
            CurveLibrary lib(v, c, std::move(entries));
            checkEntries(lib, name);
            return lib;
        }
        catch (const std::invalid_argument &e)
        {
            throw CurveLibraryError(Kind::Corrupt, name, e.what());
        }
    }

    void saveCurveLibrary(const CurveLibrary &library, const std::string &path)
    {
        writeFileAtomically(path, serializeCurveLibrary(library));
    }

    CurveLibrary loadCurveLibrary(const std::string &path)
    {
        std::string bytes;
        try
        {
            bytes = readInputFile(path, MAX_CURVE_TABLE_FILE_BYTES, "curve table");
        }
        catch (const InputFileError &e)
        {
            // Only a missing or unreadable file may be regenerated over; a folder or an oversized file
            // (a device such as /dev/zero) is not a table to replace.
            throw CurveLibraryError(e.kind() == InputFileError::Kind::Unreadable ? CurveLibraryError::Kind::Unreadable
                                                                                 : CurveLibraryError::Kind::Corrupt,
                                    path, e.reason());
        }
        return parseCurveLibrary(bytes, path);
    }

    CurveLibrary loadCurveLibrary(const std::string &path, const VehicleParams &vehicle,
                                  const CurveLibraryConfig &config)
    {
        CurveLibrary lib = loadCurveLibrary(path);
        using Kind = CurveLibraryError::Kind;
        const VehicleParams &v = lib.vehicle();
        auto vehicleField = [&](const char *field, double inFile, double wanted)
        {
            if (!(inFile == wanted)) // exact; two unbounded rates (inf) compare equal
                throw CurveLibraryError(Kind::VehicleMismatch, path,
                                        std::string(field) + " is " + describe(inFile) + " in the file, " +
                                            describe(wanted) + " wanted");
        };
        vehicleField("vehicle length", v.length, vehicle.length);
        vehicleField("vehicle max_curvature", v.maxCurvature, vehicle.maxCurvature);
        vehicleField("vehicle max_curvature_rate", v.maxCurvatureRate, vehicle.maxCurvatureRate);
        if (lib.config() != config)
            throw CurveLibraryError(Kind::ConfigMismatch, path, "the file was generated with another grid");
        return lib;
    }

    CurveLibrary loadOrGenerate(const std::string &path, const VehicleParams &vehicle, const CurveLibraryConfig &config,
                                bool regenerateCorrupt, CurveLibrarySource *source)
    {
        using Kind = CurveLibraryError::Kind;
        CurveLibrarySource how = CurveLibrarySource::Generated;
        try
        {
            CurveLibrary lib = loadCurveLibrary(path, vehicle, config);
            if (source)
                *source = CurveLibrarySource::Loaded;
            return lib;
        }
        catch (const CurveLibraryError &e)
        {
            const bool stale = e.kind() == Kind::Unreadable || e.kind() == Kind::WrongVersion ||
                               e.kind() == Kind::VehicleMismatch || e.kind() == Kind::ConfigMismatch;
            const bool damaged = e.kind() == Kind::Corrupt || e.kind() == Kind::Truncated;
            if (!stale && !(damaged && regenerateCorrupt))
                throw;
            how = stale ? CurveLibrarySource::Generated : CurveLibrarySource::Regenerated;
        }
        CurveLibrary lib = CurveLibrary::generate(vehicle, config);
        saveCurveLibrary(lib, path);
        if (source)
            *source = how;
        return lib;
    }

    std::string curveLibraryCsv(const CurveLibrary &library)
    {
        std::string out = "index,start_level,end_level,r,beta,kappa0,kappa_f,a,b,c,s_f,dx,dy,dtheta\n";
        for (std::size_t i = 0; i < library.size(); ++i)
        {
            const CurveEntry &e = library.entry(i);
            out += std::to_string(i) + ',' + std::to_string(e.startLevel) + ',' + std::to_string(e.endLevel);
            for (double x : {e.r, e.beta, e.kappa0, e.kappaF, e.a, e.b, e.c, e.sf, e.dx, e.dy, e.dtheta})
                out += ',' + formatRoundTrip(x);
            out += '\n';
        }
        return out;
    }
} // namespace lastmile
