#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "TestTempDir.h"
#include "lastmile/core/PgmImage.h"

using namespace lastmile;

TEST(PgmImage, ReadsBinaryAndAsciiWithComments)
{
    const std::string p5 =
        std::string("P5\n# a comment\n3 2 # trailing comment\n255\n") + std::string("\x00\x80\xff\x01\x02\x03", 6);
    const PgmImage a = parsePgm(p5);
    EXPECT_EQ(a.width, 3);
    EXPECT_EQ(a.height, 2);
    EXPECT_EQ(a.maxval, 255);
    EXPECT_EQ(a.at(0, 0), 0);
    EXPECT_EQ(a.at(1, 0), 128);
    EXPECT_EQ(a.at(2, 0), 255);
    EXPECT_EQ(a.at(2, 1), 3);

    const PgmImage b = parsePgm("P2\n# comment\n3 2\n# another\n15\n0 7 15\n1 2\n3\n");
    EXPECT_EQ(b.maxval, 15);
    EXPECT_EQ(b.at(1, 0), 7);
    EXPECT_EQ(b.at(2, 0), 15);
    EXPECT_EQ(b.at(0, 1), 1);
}

TEST(PgmImage, SixteenBitIsBigEndian)
{
    const std::string p5 = std::string("P5 2 1 65535\n") + std::string("\x01\x02\xff\xfe", 4);
    const PgmImage img = parsePgm(p5);
    EXPECT_EQ(img.at(0, 0), 0x0102);
    EXPECT_EQ(img.at(1, 0), 0xfffe);
}

TEST(PgmImage, FormatParseRoundTripOverRandomImages)
{
    std::mt19937_64 rng(21);
    for (int c = 0; c < 40; ++c)
    {
        PgmImage img;
        img.width = 1 + static_cast<int>(rng() % 17);
        img.height = 1 + static_cast<int>(rng() % 9);
        img.maxval = (c % 3 == 0) ? 65535 : (c % 3 == 1 ? 255 : 1 + static_cast<int>(rng() % 1000));
        for (int i = 0; i < img.width * img.height; ++i)
            img.pixels.push_back(static_cast<std::uint16_t>(rng() % (static_cast<unsigned>(img.maxval) + 1)));
        for (bool binary : {true, false})
        {
            const PgmImage back = parsePgm(formatPgm(img, binary));
            ASSERT_EQ(back.width, img.width);
            ASSERT_EQ(back.height, img.height);
            ASSERT_EQ(back.maxval, img.maxval);
            ASSERT_EQ(back.pixels, img.pixels);
        }
    }
}

TEST(PgmImage, CorruptImagesAreRejected)
{
    const char *cases[] = {
        "",                         // empty
        "P6\n1 1\n255\n\x01",       // colour PPM
        "P5\n2 2\n255\n\x01\x02",   // truncated raster
        "P5\n2 2\n255",             // no raster
        "P5\n0 2\n255\n",           // zero width
        "P5\n2 x\n255\n\x01",       // bad height
        "P5\n1 1\n0\n\x00",         // maxval 0
        "P5\n1 1\n70000\n\x00\x00", // maxval too large
        "P2\n2 1\n10\n3 11\n",      // value above maxval
        "P2\n2 1\n10\n3\n",         // missing value
        "P2\n2 1\n10\n3 -1\n",      // negative value
        "P5\n100000 100000\n255\n", // absurd size
    };
    for (const char *c : cases)
        EXPECT_THROW(parsePgm(c), std::runtime_error) << c;
    EXPECT_THROW(parsePgm(std::string("P5\n1 1\n255\n", 11)), std::runtime_error);
    test::TempDir dir;
    try
    {
        readPgm(dir.file("nope.pgm"));
        ADD_FAILURE() << "missing file accepted";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_NE(std::string(e.what()).find("nope.pgm"), std::string::npos);
    }
}
