#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "TestTempDir.h"
#include "lastmile/core/Trajectory.h"

using namespace lastmile;

namespace
{
    /** A finite double from random bits: exercises subnormals, huge and tiny exponents. */
    double randomFinite(std::mt19937_64 &rng)
    {
        for (;;)
        {
            const std::uint64_t bits = rng();
            double v;
            std::memcpy(&v, &bits, sizeof v);
            if (std::isfinite(v))
                return v;
        }
    }

    bool sameBits(double a, double b)
    {
        return std::memcmp(&a, &b, sizeof a) == 0;
    }
} // namespace

TEST(TrajectoryCsv, RoundTripIsBitExact)
{
    test::TempDir dir;
    std::mt19937_64 rng(7);
    Trajectory tr;
    for (int i = 0; i < 500; ++i)
        tr.push_back({randomFinite(rng), randomFinite(rng), randomFinite(rng), randomFinite(rng), randomFinite(rng),
                      randomFinite(rng), randomFinite(rng), randomFinite(rng)});
    tr.push_back({0.1, -0.0, 1e-310, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                  std::numeric_limits<double>::lowest(), 1.0 / 3.0, -2.5});
    const std::string path = dir.file("traj.csv");
    writeTrajectoryCsv(path, tr);
    const Trajectory back = readTrajectoryCsv(path);
    ASSERT_EQ(back.size(), tr.size());
    for (std::size_t i = 0; i < tr.size(); ++i)
    {
        const TrajectorySample &a = tr[i], &b = back[i];
        ASSERT_TRUE(sameBits(a.t, b.t) && sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.theta, b.theta) &&
                    sameBits(a.kappa, b.kappa) && sameBits(a.s, b.s) && sameBits(a.v, b.v) && sameBits(a.a, b.a))
            << "row " << i;
    }
    EXPECT_EQ(readFile(path).substr(0, 24), std::string(TRAJECTORY_CSV_HEADER) + "\n");
}

TEST(TrajectoryCsv, NonFiniteValuesAreNotWritten)
{
    test::TempDir dir;
    const std::string path = dir.file("bad.csv");
    Trajectory tr{{0, 0, 0, 0, 0, 0, 0, 0}, {0.1, std::nan(""), 0, 0, 0, 0, 0, 0}};
    EXPECT_THROW(writeTrajectoryCsv(path, tr), std::runtime_error);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TrajectoryCsv, MalformedFilesAreRejectedWithTheLine)
{
    test::TempDir dir;
    const std::string good = "t,x,y,theta,kappa,s,v,a\n0,0,0,0,0,0,0,0\n";
    const std::pair<const char *, std::string> cases[] = {
        {"bad header", "t,x,y,theta,kappa,s,v\n0,0,0,0,0,0,0,0\n"},
        {"empty file", ""},
        {"seven fields", good + "0.1,0,0,0,0,0,0\n"},
        {"nine fields", good + "0.1,0,0,0,0,0,0,0,0\n"},
        {"not a number", good + "0.1,0,zero,0,0,0,0,0\n"},
        {"empty field", good + "0.1,,0,0,0,0,0,0\n"},
        {"nan", good + "0.1,nan,0,0,0,0,0,0\n"},
        {"inf", good + "0.1,0,0,inf,0,0,0,0\n"},
        {"trailing comma", good + "0.1,0,0,0,0,0,0,0,\n"},
        {"trailing junk", good + "0.1,0,0,0,0,0,0,0x\n"},
    };
    for (const auto &c : cases)
    {
        const std::string path = dir.write("m.csv", c.second);
        try
        {
            readTrajectoryCsv(path);
            ADD_FAILURE() << c.first << ": accepted";
        }
        catch (const std::runtime_error &e)
        {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << c.first << ": " << e.what();
        }
    }
    EXPECT_THROW(readTrajectoryCsv(dir.file("missing.csv")), std::runtime_error);
    EXPECT_EQ(readTrajectoryCsv(dir.write("ok.csv", good)).size(), 1u);
}

TEST(TrajectoryLimits, RoundingBeyondALimitIsSnappedOntoItAndRealExcessIsKept)
{
    EXPECT_EQ(snapToLimit(1.0000000000000002, 1.0), 1.0);
    EXPECT_EQ(snapToLimit(-0.2500000000000005, 0.25), -0.25);
    EXPECT_EQ(snapToLimit(1.0 + 1e-6, 1.0), 1.0 + 1e-6); // a real violation stays visible
    EXPECT_EQ(snapToLimit(0.7, 1.0), 0.7);
    EXPECT_EQ(snapToLimit(-1e-17, 0.0), 0.0);
    EXPECT_TRUE(std::isnan(snapToLimit(NAN, 1.0)));
    VehicleParams v;
    Trajectory t(2);
    t[0].kappa = std::nextafter(v.maxCurvature, 1.0);
    t[0].a = -std::nextafter(v.maxAccel, 2.0 * v.maxAccel);
    t[0].v = std::nextafter(v.maxSpeed, 2.0 * v.maxSpeed);
    t[1].v = -1e-18;
    t[1].a = 2.0 * v.maxAccel;
    snapRoundingToLimits(t, v);
    EXPECT_EQ(t[0].kappa, v.maxCurvature);
    EXPECT_EQ(t[0].a, -v.maxAccel);
    EXPECT_EQ(t[0].v, v.maxSpeed);
    EXPECT_EQ(t[1].v, 0.0);
    EXPECT_EQ(t[1].a, 2.0 * v.maxAccel);
}
