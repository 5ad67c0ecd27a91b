// A curve table is checked against its own limits when it is read (a table with a valid checksum
// can still hold an impossible curve), and every vehicle the scenario reader accepts gets a
// non-empty curve library.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/core/InputLimits.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"
#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

using namespace lastmile;

namespace
{
    VehicleParams defaultCar()
    {
        VehicleParams v;
        v.maxCurvatureRate = 0.15;
        return v;
    }

    /** A small grid, so that tables are quick to make. */
    CurveLibraryConfig smallGrid(const VehicleParams &v)
    {
        CurveLibraryConfig c = CurveLibraryConfig::defaultsFor(v);
        c.radiusCount = 2;
        c.azimuthCount = 3;
        c.headingCount = 1;
        c.curvatureLevelCount = 3;
        return c;
    }

    /** The file bytes of a table holding \e entries: a valid checksum whatever they say. */
    std::string tableWith(const std::vector<CurveEntry> &entries)
    {
        const CurveLibrary lib = CurveLibrary::generate(defaultCar(), smallGrid(defaultCar()));
        return serializeCurveLibrary(CurveLibrary(lib.vehicle(), lib.config(), entries));
    }

    std::string errorOf(const std::string &bytes)
    {
        try
        {
            parseCurveLibrary(bytes, "t.bin");
        }
        catch (const CurveLibraryError &e)
        {
            EXPECT_EQ(e.kind(), CurveLibraryError::Kind::Corrupt) << e.what();
            return e.what();
        }
        return "accepted";
    }

    /** \e bytes with the little-endian uint32 at \e offset set to \e value and the checksum redone. */
    std::string patched(std::string bytes, std::size_t offset, std::uint32_t value)
    {
        for (int i = 0; i < 4; ++i)
            bytes[offset + i] = static_cast<char>(value >> (8 * i));
        const std::uint64_t h = curveLibraryChecksum(bytes.data(), bytes.size() - 8);
        for (int i = 0; i < 8; ++i)
            bytes[bytes.size() - 8 + i] = static_cast<char>(h >> (8 * i));
        return bytes;
    }
} // namespace

TEST(CurveTableLimits, AnEntryBeyondTheTablesOwnLimitsIsCorrupt)
{
    const CurveLibrary lib = CurveLibrary::generate(defaultCar(), smallGrid(defaultCar()));
    ASSERT_GT(lib.size(), 0u);
    const std::vector<CurveEntry> good = lib.entries();
    EXPECT_EQ(errorOf(tableWith(good)), "accepted"); // control: the table as generated

    std::vector<CurveEntry> longCurve = good;
    longCurve[0].sf = 5e5; // the end pose no longer matches either; the length is reported first
    EXPECT_NE(errorOf(tableWith(longCurve)).find("entry 0: length 5e+05 m is not below"), std::string::npos);

    std::vector<CurveEntry> sharp = good;
    sharp[1].a += 1.0; // curvature grows by 1/m per metre: far above 0.25
    EXPECT_NE(errorOf(tableWith(sharp)).find("entry 1: curvature"), std::string::npos);

    std::vector<CurveEntry> moved = good;
    moved[2].dx += 1e-6;
    EXPECT_NE(errorOf(tableWith(moved)).find("entry 2: the stored end pose"), std::string::npos);
}

TEST(CurveTableLimits, AGridTooLargeToIndexIsCorrupt)
{
    const std::string good = tableWith(CurveLibrary::generate(defaultCar(), smallGrid(defaultCar())).entries());
    // The radius and azimuth counts follow magic (8), version (4), 3 vehicle and 5 config doubles.
    const std::size_t radiusCountAt = 8 + 4 + 8 * 8, azimuthCountAt = radiusCountAt + 4;
    EXPECT_EQ(errorOf(patched(patched(good, radiusCountAt, 2), azimuthCountAt, 3)), "accepted"); // control
    EXPECT_NE(errorOf(patched(patched(good, radiusCountAt, 255), azimuthCountAt, 255)).find("too large to index"),
              std::string::npos);
}

TEST(CurveTableLimits, AnOversizedFileIsNotReadWhole)
{
    try
    {
        loadCurveLibrary("/dev/zero");
        ADD_FAILURE() << "accepted /dev/zero";
    }
    catch (const CurveLibraryError &e)
    {
        // Corrupt, not Unreadable: loadOrGenerate() must not regenerate over it.
        EXPECT_EQ(e.kind(), CurveLibraryError::Kind::Corrupt);
        EXPECT_NE(std::string(e.what()).find("larger than"), std::string::npos) << e.what();
    }
}

TEST(CurveTableLimits, EveryAcceptedVehicleCornerHasCurves)
{
    // The corners of the accepted (length, max_curvature, max_curvature_rate) ranges, with the
    // max_curvature * length product at its own limits: each library has straight-ahead curves (the
    // middle level). (With the slowest curvature rate and the sharpest turning the outer levels can
    // be empty: no curve of the car's length can unwind that curvature.)
    const double lengths[] = {VEHICLE_LENGTH_RANGE.min, 4.0, VEHICLE_LENGTH_RANGE.max};
    const double rates[] = {MAX_CURVATURE_RATE_RANGE.min, MAX_CURVATURE_RATE_RANGE.max,
                            std::numeric_limits<double>::infinity()};
    for (double length : lengths)
        for (double product : {CURVATURE_LENGTH_PRODUCT_RANGE.min, CURVATURE_LENGTH_PRODUCT_RANGE.max})
            for (double rate : rates)
            {
                VehicleParams v;
                v.length = length;
                v.maxCurvature = std::clamp(product / length, MAX_CURVATURE_RANGE.min, MAX_CURVATURE_RANGE.max);
                v.maxCurvatureRate = rate;
                const CurveLibrary lib = CurveLibrary::generate(v);
                EXPECT_FALSE(lib.levelEntries(lib.curvatureLevelCount() / 2).empty())
                    << "length " << length << " max_curvature " << v.maxCurvature << " rate " << rate;
            }
    // Control: a car far outside the ranges gets no curves at all.
    VehicleParams tiny;
    tiny.length = 1e-300;
    EXPECT_EQ(CurveLibrary::generate(tiny).size(), 0u);
}
