#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <unistd.h>

#include "CurveTestUtil.h"
#include "lastmile/core/FileUtil.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

using namespace lastmile;
using Kind = CurveLibraryError::Kind;

namespace
{
    VehicleParams defaultCar()
    {
        VehicleParams v;
        v.maxCurvatureRate = 0.15;
        return v;
    }

    const CurveLibrary &defaultLibrary()
    {
        static const CurveLibrary lib = CurveLibrary::generate(defaultCar());
        return lib;
    }

    /** A fresh folder per test, removed at the end. */
    class TempDir
    {
    public:
        TempDir()
        {
            const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
            path_ = std::filesystem::temp_directory_path() /
                    ("lastmile_curves_" + std::to_string(::getpid()) + "_" + info->name());
            std::filesystem::remove_all(path_);
            std::filesystem::create_directories(path_);
        }
        ~TempDir() { std::filesystem::remove_all(path_); }
        std::string file(const std::string &name) const { return (path_ / name).string(); }

    private:
        std::filesystem::path path_;
    };

    Kind loadKind(const std::string &bytes)
    {
        try
        {
            parseCurveLibrary(bytes, "mem");
        }
        catch (const CurveLibraryError &e)
        {
            return e.kind();
        }
        ADD_FAILURE() << "no error";
        return Kind::Unreadable;
    }

    bool bitwiseEqual(const CurveEntry &a, const CurveEntry &b)
    {
        const double da[] = {a.r, a.beta, a.kappa0, a.kappaF, a.a, a.b, a.c, a.sf, a.dx, a.dy, a.dtheta};
        const double db[] = {b.r, b.beta, b.kappa0, b.kappaF, b.a, b.b, b.c, b.sf, b.dx, b.dy, b.dtheta};
        return std::memcmp(da, db, sizeof da) == 0 && a.startLevel == b.startLevel && a.endLevel == b.endLevel &&
               a.radiusIndex == b.radiusIndex && a.azimuthIndex == b.azimuthIndex && a.headingIndex == b.headingIndex;
    }
} // namespace

TEST(CurveLibrary, EveryEntryRecheckedByFineQuadrature)
{
    const CurveLibrary &lib = defaultLibrary();
    const VehicleParams v = defaultCar();
    ASSERT_GT(lib.size(), 500u);
    for (std::size_t i = 0; i < lib.size(); ++i)
    {
        const CurveEntry &e = lib.entry(i);
        const CubicCurvatureCurve c = e.curve();
        const Pose2 ref = test::simpsonEndPose(c);
        ASSERT_LT(std::hypot(ref.x - e.dx, ref.y - e.dy), 1e-9) << "entry " << i;
        ASSERT_NEAR(ref.theta, e.dtheta, 1e-12);
        // It ends on its grid point: distance r at azimuth beta.
        ASSERT_NEAR(std::hypot(ref.x, ref.y), e.r, 1e-7) << "entry " << i;
        ASSERT_NEAR(std::atan2(ref.y, ref.x), e.beta, 1e-7) << "entry " << i;
        ASSERT_LT(e.sf, v.length);
        ASSERT_EQ(e.kappa0, lib.curvatureLevel(e.startLevel));
        ASSERT_NEAR(c.kappaAt(e.sf), lib.curvatureLevel(e.endLevel), 1e-9);
        double maxK = 0, maxRate = 0;
        for (int j = 0; j <= 400; ++j)
        {
            maxK = std::max(maxK, std::abs(c.kappaAt(e.sf * j / 400)));
            maxRate = std::max(maxRate, std::abs(c.curvatureRateAt(e.sf * j / 400)));
        }
        ASSERT_LE(maxK, v.maxCurvature + 1e-9) << "entry " << i;
        ASSERT_LE(maxRate, v.maxCurvatureRate + 1e-9) << "entry " << i;
        ASSERT_LE(c.maxAbsCurvature(), v.maxCurvature * (1 + 1e-9) + 1e-9);
        ASSERT_LE(c.maxAbsCurvatureRate(), v.maxCurvatureRate * (1 + 1e-9) + 1e-9);
    }
}

TEST(CurveLibrary, CurvatureLevelsAreSymmetricWithZero)
{
    const CurveLibrary &lib = defaultLibrary();
    const int n = lib.curvatureLevelCount();
    EXPECT_EQ(lib.curvatureLevel(n / 2), 0.0);
    EXPECT_EQ(lib.curvatureLevel(0), -0.25);
    EXPECT_EQ(lib.curvatureLevel(n - 1), 0.25);
    std::mt19937 rng(43);
    std::uniform_real_distribution<double> k(-0.5, 0.5);
    for (int i = 0; i < 1000; ++i)
    {
        const double kappa = k(rng);
        int best = 0;
        for (int j = 1; j < n; ++j)
            if (std::abs(lib.curvatureLevel(j) - kappa) < std::abs(lib.curvatureLevel(best) - kappa))
                best = j;
        EXPECT_EQ(lib.nearestCurvatureLevel(kappa), best) << kappa;
    }
    EXPECT_EQ(lib.exactCurvatureLevel(0.0), n / 2);
    EXPECT_EQ(lib.exactCurvatureLevel(0.01), -1);
    EXPECT_EQ(lib.nearestCurvatureLevel(std::nan("")), n / 2);
}

TEST(CurveLibrary, LookupMatchesBruteForceNearestCell)
{
    const CurveLibrary &lib = defaultLibrary();
    const CurveLibraryConfig &c = lib.config();
    std::mt19937 rng(47);
    std::uniform_real_distribution<double> r(0.0, 5.0), b(-1.0, 1.0);
    for (int i = 0; i < 3000; ++i)
    {
        const int level = static_cast<int>(rng() % lib.curvatureLevelCount());
        const double rr = r(rng), beta = b(rng);
        // Brute force: the ring and azimuth nearest to the clamped query.
        int ri = 0;
        for (int j = 1; j < c.radiusCount; ++j)
            if (std::abs(lib.radius(j) - rr) < std::abs(lib.radius(ri) - rr))
                ri = j;
        int bi = 0;
        for (int j = 1; j < c.azimuthCount; ++j)
            if (std::abs(lib.azimuth(level, ri, j) - beta) < std::abs(lib.azimuth(level, ri, bi) - beta))
                bi = j;
        const CurveEntryRange got = lib.lookup(level, rr, beta);
        const CurveEntryRange exact = lib.cell(level, ri, bi);
        if (!exact.empty())
        {
            EXPECT_EQ(got.begin, exact.begin);
            EXPECT_EQ(got.end, exact.end);
        }
        ASSERT_FALSE(got.empty()); // redirected to a neighbour when the nearest cell has no feasible curve
        for (std::size_t j = got.begin; j < got.end; ++j)
        {
            EXPECT_EQ(lib.entry(j).startLevel, level);
            if (!exact.empty())
            {
                EXPECT_EQ(lib.entry(j).radiusIndex, ri);
                EXPECT_EQ(lib.entry(j).azimuthIndex, bi);
            }
        }
    }
    // Every entry is found by looking up its own grid point.
    for (std::size_t i = 0; i < lib.size(); ++i)
    {
        const CurveEntry &e = lib.entry(i);
        const CurveEntryRange got = lib.lookup(e.startLevel, e.r, e.beta);
        ASSERT_TRUE(got.begin <= i && i < got.end) << "entry " << i;
    }
    EXPECT_THROW(lib.lookup(-1, 1.0, 0.0), std::out_of_range);
    EXPECT_THROW(lib.lookup(lib.curvatureLevelCount(), 1.0, 0.0), std::out_of_range);
}

// An empty cell is redirected to the nearest non-empty cell of its level: fewest rings away, then
// fewest azimuths, then nearest the straight-ahead azimuth, ties to the lower ring and azimuth. The
// oracle is the full search over all cells of the level, on sparse random tables (a few entries
// each, so most cells are empty and ties are common).
TEST(CurveLibrary, EmptyCellsRedirectToTheBruteForceNearestCell)
{
    const VehicleParams car = defaultCar();
    CurveLibraryConfig grid = CurveLibraryConfig::defaultsFor(car);
    grid.radiusCount = 7;
    grid.azimuthCount = 11;
    grid.headingCount = 1;
    grid.curvatureLevelCount = 3;
    std::mt19937 rng(5);
    int redirected = 0;
    for (int table = 0; table < 40; ++table)
    {
        std::set<std::tuple<int, int, int>> cells;
        const int count = 1 + static_cast<int>(rng() % 12);
        for (int i = 0; i < count; ++i)
            cells.insert({static_cast<int>(rng() % 3), static_cast<int>(rng() % 7), static_cast<int>(rng() % 11)});
        std::vector<CurveEntry> entries;
        for (const auto &[k, r, b] : cells)
        {
            CurveEntry e;
            e.startLevel = static_cast<std::uint8_t>(k);
            e.radiusIndex = static_cast<std::uint8_t>(r);
            e.azimuthIndex = static_cast<std::uint8_t>(b);
            e.sf = e.dx = 1.0;
            entries.push_back(e);
        }
        const CurveLibrary lib(car, grid, entries);
        for (int k = 0; k < 3; ++k)
            for (int r = 0; r < 7; ++r)
            {
                double lo, hi;
                lib.azimuthRange(k, r, lo, hi);
                if (!(hi > lo))
                    continue;     // one azimuth point: every query lands on azimuth 0
                int straight = 0; // the grid point nearest to azimuth 0, ties to the lower index
                for (int b = 1; b < 11; ++b)
                    if (std::abs(lib.azimuth(k, r, b)) < std::abs(lib.azimuth(k, r, straight)) - 1e-12)
                        straight = b;
                for (int b = 0; b < 11; ++b)
                {
                    if (!lib.cell(k, r, b).empty())
                        continue;
                    bool found = false;
                    std::tuple<int, int, int> best, bestCell;
                    for (int r2 = 0; r2 < 7; ++r2)
                        for (int b2 = 0; b2 < 11; ++b2)
                        {
                            const auto key =
                                std::make_tuple(std::abs(r2 - r), std::abs(b2 - b), std::abs(b2 - straight));
                            if (!lib.cell(k, r2, b2).empty() && (!found || key < best))
                            {
                                best = key;
                                bestCell = {k, r2, b2};
                                found = true;
                            }
                        }
                    const CurveEntryRange got = lib.lookup(k, lib.radius(r), lib.azimuth(k, r, b));
                    if (!found)
                    {
                        EXPECT_TRUE(got.empty());
                        continue;
                    }
                    const auto [k2, r2, b2] = bestCell;
                    const CurveEntryRange want = lib.cell(k2, r2, b2);
                    EXPECT_EQ(got.begin, want.begin) << "table " << table << " cell " << k << "," << r << "," << b;
                    ++redirected;
                }
            }
    }
    EXPECT_GT(redirected, 1000);
}

TEST(CurveLibrary, LevelEntriesAreExactlyTheEntriesOfThatLevel)
{
    const CurveLibrary &lib = defaultLibrary();
    std::size_t total = 0;
    for (int level = 0; level < lib.curvatureLevelCount(); ++level)
    {
        const CurveEntryRange r = lib.levelEntries(level);
        total += r.size();
        std::size_t brute = 0;
        for (const CurveEntry &e : lib.entries())
            brute += e.startLevel == level ? 1 : 0;
        EXPECT_EQ(r.size(), brute);
        for (std::size_t i = r.begin; i < r.end; ++i)
            EXPECT_EQ(lib.entry(i).startLevel, level);
    }
    EXPECT_EQ(total, lib.size());
}

// Without a curvature-rate limit the library keeps curves that turn their curvature faster than the
// default car's 0.15 1/m^2 and spans wider azimuths. Oracle: the library of the same grid for the rate-
// limited car, built alongside (a generator that ignored the missing limit would give exactly that one,
// and this test would fail): more entries, some above the rate (brute force over the curves, none in
// the limited library), every azimuth span containing the limited one's, |kappa| <= kmax throughout.
TEST(CurveLibrary, UnboundedRateVehicleGivesMoreCurves)
{
    const VehicleParams limited = defaultCar();
    VehicleParams free = limited;
    free.maxCurvatureRate = std::numeric_limits<double>::infinity();
    CurveLibraryConfig c = CurveLibraryConfig::defaultsFor(limited);
    c.azimuthCount = 5;
    const CurveLibrary a = CurveLibrary::generate(free, c), b = CurveLibrary::generate(limited, c);
    EXPECT_GT(a.size(), b.size());
    const auto aboveRate = [&](const CurveLibrary &lib)
    {
        std::size_t n = 0;
        for (const CurveEntry &e : lib.entries())
        {
            EXPECT_LE(e.curve().maxAbsCurvature(), free.maxCurvature * (1 + 1e-9) + 1e-9);
            n += e.curve().maxAbsCurvatureRate() > limited.maxCurvatureRate * (1 + 1e-6) ? 1 : 0;
        }
        return n;
    };
    EXPECT_GT(aboveRate(a), 0u);
    EXPECT_EQ(aboveRate(b), 0u);
    for (int level = 0; level < c.curvatureLevelCount; ++level)
        for (int ring = 0; ring < c.radiusCount; ++ring)
        {
            double aLo, aHi, bLo, bHi;
            a.azimuthRange(level, ring, aLo, aHi);
            b.azimuthRange(level, ring, bLo, bHi);
            EXPECT_LE(aLo, bLo) << "level " << level << " ring " << ring;
            EXPECT_GE(aHi, bHi) << "level " << level << " ring " << ring;
        }
}

TEST(CurveLibrary, BadVehicleOrConfigNamesTheField)
{
    VehicleParams v = defaultCar();
    v.maxCurvature = 0.0;
    try
    {
        CurveLibrary::generate(v);
        FAIL();
    }
    catch (const std::invalid_argument &e)
    {
        EXPECT_NE(std::string(e.what()).find("max_curvature"), std::string::npos) << e.what();
    }
    CurveLibraryConfig c = CurveLibraryConfig::defaultsFor(defaultCar());
    c.curvatureLevelCount = 8;
    try
    {
        CurveLibrary::generate(defaultCar(), c);
        FAIL();
    }
    catch (const std::invalid_argument &e)
    {
        EXPECT_NE(std::string(e.what()).find("curvatureLevelCount"), std::string::npos) << e.what();
    }
    c = CurveLibraryConfig::defaultsFor(defaultCar());
    c.minRadius = std::nan("");
    EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(CurveLibraryFile, SaveLoadRoundTripIsBitwise)
{
    const TempDir dir;
    const CurveLibrary &lib = defaultLibrary();
    const std::string path = dir.file("table.bin");
    saveCurveLibrary(lib, path);
    const CurveLibrary back = loadCurveLibrary(path, lib.vehicle(), lib.config());
    ASSERT_EQ(back.size(), lib.size());
    for (std::size_t i = 0; i < lib.size(); ++i)
        ASSERT_TRUE(bitwiseEqual(back.entry(i), lib.entry(i))) << "entry " << i;
    EXPECT_EQ(serializeCurveLibrary(back), readFile(path));
    EXPECT_LT(readFile(path).size(), 2u * 1024 * 1024);
    for (std::size_t i = 0; i < lib.size(); i += 37)
    {
        const CurveEntry &e = lib.entry(i);
        const CurveEntryRange a = lib.lookup(e.startLevel, e.r, e.beta), b = back.lookup(e.startLevel, e.r, e.beta);
        EXPECT_EQ(a.begin, b.begin);
        EXPECT_EQ(a.end, b.end);
    }
}

TEST(CurveLibraryFile, DamagedFilesAreRejectedWithTheRightError)
{
    const std::string good = serializeCurveLibrary(defaultLibrary());
    // Flipped bytes anywhere after the version: checksum mismatch (or, in the count field, a size mismatch).
    std::mt19937 rng(53);
    for (int i = 0; i < 200; ++i)
    {
        std::string bad = good;
        const std::size_t at = 12 + rng() % (bad.size() - 12);
        bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
        const Kind k = loadKind(bad);
        EXPECT_TRUE(k == Kind::Corrupt || k == Kind::Truncated) << "byte " << at;
    }
    std::string flipped = good;
    flipped[good.size() / 2] ^= 0x10;
    EXPECT_EQ(loadKind(flipped), Kind::Corrupt);
    EXPECT_EQ(loadKind(good.substr(0, good.size() - 1)), Kind::Truncated);
    EXPECT_EQ(loadKind(good.substr(0, good.size() / 2)), Kind::Truncated);
    EXPECT_EQ(loadKind(good.substr(0, 20)), Kind::Truncated);
    EXPECT_EQ(loadKind(good.substr(0, 4)), Kind::Truncated);
    EXPECT_EQ(loadKind(good + "x"), Kind::Corrupt);
    EXPECT_EQ(loadKind(""), Kind::Truncated);
    EXPECT_EQ(loadKind("{\"json\": true, \"padding\": \"................................................\"}"),
              Kind::WrongMagic);
    std::string version = good;
    version[8] = 2; // little-endian version field follows the 8-byte magic
    EXPECT_EQ(loadKind(version), Kind::WrongVersion);
    try
    {
        parseCurveLibrary(version, "old.bin");
    }
    catch (const CurveLibraryError &e)
    {
        EXPECT_NE(std::string(e.what()).find("old.bin"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("version 2"), std::string::npos) << e.what();
    }
}

TEST(CurveLibraryFile, MismatchedVehicleOrGridIsReported)
{
    const TempDir dir;
    const std::string path = dir.file("table.bin");
    saveCurveLibrary(defaultLibrary(), path);
    VehicleParams other = defaultCar();
    other.maxCurvature = 0.2;
    try
    {
        loadCurveLibrary(path, other, CurveLibraryConfig::defaultsFor(other));
        FAIL();
    }
    catch (const CurveLibraryError &e)
    {
        EXPECT_EQ(e.kind(), Kind::VehicleMismatch);
        EXPECT_NE(std::string(e.what()).find("max_curvature"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    CurveLibraryConfig grid = CurveLibraryConfig::defaultsFor(defaultCar());
    grid.azimuthCount = 7;
    try
    {
        loadCurveLibrary(path, defaultCar(), grid);
        FAIL();
    }
    catch (const CurveLibraryError &e)
    {
        EXPECT_EQ(e.kind(), Kind::ConfigMismatch);
    }
    try
    {
        loadCurveLibrary(dir.file("missing.bin"));
        FAIL();
    }
    catch (const CurveLibraryError &e)
    {
        EXPECT_EQ(e.kind(), Kind::Unreadable);
    }
}

TEST(CurveLibraryFile, LoadOrGenerateRegeneratesOnlyWhenAllowed)
{
    const TempDir dir;
    const std::string path = dir.file("table.bin");
    const VehicleParams v = defaultCar();
    const CurveLibraryConfig c = CurveLibraryConfig::defaultsFor(v);
    CurveLibrarySource how;
    const CurveLibrary a = loadOrGenerate(path, v, c, false, &how);
    EXPECT_EQ(how, CurveLibrarySource::Generated);
    ASSERT_TRUE(std::filesystem::exists(path));
    const CurveLibrary b = loadOrGenerate(path, v, c, false, &how);
    EXPECT_EQ(how, CurveLibrarySource::Loaded);
    EXPECT_EQ(a.size(), b.size());

    VehicleParams other = v;
    other.length = 5.0;
    const CurveLibrary d = loadOrGenerate(path, other, CurveLibraryConfig::defaultsFor(other), false, &how);
    EXPECT_EQ(how, CurveLibrarySource::Generated);
    EXPECT_EQ(loadCurveLibrary(path).vehicle().length, 5.0); // rewritten for the new vehicle

    std::string bytes = readFile(path);
    bytes[bytes.size() / 2] ^= 0x01;
    writeFileAtomically(path, bytes);
    EXPECT_THROW(loadOrGenerate(path, other, CurveLibraryConfig::defaultsFor(other)), CurveLibraryError);
    EXPECT_EQ(readFile(path), bytes); // a corrupt file is left alone
    loadOrGenerate(path, other, CurveLibraryConfig::defaultsFor(other), true, &how);
    EXPECT_EQ(how, CurveLibrarySource::Regenerated);
    EXPECT_NO_THROW(loadCurveLibrary(path, other, CurveLibraryConfig::defaultsFor(other)));
}

TEST(CurveLibraryFile, CsvHasHeaderAndOneRowPerEntry)
{
    const CurveLibrary &lib = defaultLibrary();
    const std::string csv = curveLibraryCsv(lib);
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "index,start_level,end_level,r,beta,kappa0,kappa_f,a,b,c,s_f,dx,dy,dtheta");
    std::size_t rows = 0;
    while (std::getline(in, line))
    {
        if (rows == 5)
        {
            // Values round-trip exactly.
            std::vector<double> v;
            std::stringstream ss(line);
            std::string cell;
            while (std::getline(ss, cell, ','))
                v.push_back(std::stod(cell));
            ASSERT_EQ(v.size(), 14u);
            const CurveEntry &e = lib.entry(5);
            EXPECT_EQ(v[7], e.a);
            EXPECT_EQ(v[10], e.sf);
            EXPECT_EQ(v[13], e.dtheta);
        }
        ++rows;
    }
    EXPECT_EQ(rows, lib.size());
}
