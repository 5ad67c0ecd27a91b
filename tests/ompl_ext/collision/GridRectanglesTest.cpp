#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "lastmile/core/GridRectangles.h"

#include "RandomWorlds.h"

using namespace lastmile;

namespace
{
    /** Every occupied cell is covered exactly once, every free cell never. */
    void expectExactCover(const OccupancyGridObstacle &g, const std::vector<CellRectangle> &rects)
    {
        std::vector<int> cover(g.occupied.size(), 0);
        for (const auto &r : rects)
        {
            ASSERT_GE(r.col, 0);
            ASSERT_GE(r.row, 0);
            ASSERT_GT(r.cols, 0);
            ASSERT_GT(r.rows, 0);
            ASSERT_LE(r.col + r.cols, g.cols);
            ASSERT_LE(r.row + r.rows, g.rows);
            for (int row = r.row; row < r.row + r.rows; ++row)
                for (int col = r.col; col < r.col + r.cols; ++col)
                    ++cover[static_cast<std::size_t>(row * g.cols + col)];
        }
        for (int row = 0; row < g.rows; ++row)
            for (int col = 0; col < g.cols; ++col)
                EXPECT_EQ(cover[static_cast<std::size_t>(row * g.cols + col)], g.isOccupied(col, row) ? 1 : 0)
                    << "cell " << col << ", " << row;
    }
} // namespace

TEST(GridRectangles, RandomGridsAreCoveredExactlyOnce)
{
    for (unsigned seed = 0; seed < 200; ++seed)
    {
        std::mt19937 rng(seed);
        std::uniform_int_distribution<int> size(1, 40);
        const double density = (seed % 5) * 0.2;
        const auto g = test::randomGrid(rng, Eigen::Vector2d::Zero(), size(rng), size(rng), 0.1, density);
        const auto rects = mergeOccupiedCells(g);
        SCOPED_TRACE(seed);
        expectExactCover(g, rects);
        std::size_t occupied = 0;
        for (auto c : g.occupied)
            occupied += c != 0;
        EXPECT_LE(rects.size(), occupied);
    }
}

TEST(GridRectangles, FullGridIsOneRectangleAndEmptyGridNone)
{
    OccupancyGridObstacle g;
    g.cols = 13;
    g.rows = 7;
    g.occupied.assign(13 * 7, 1);
    const auto full = mergeOccupiedCells(g);
    ASSERT_EQ(full.size(), 1u);
    EXPECT_EQ(full[0].cols, 13);
    EXPECT_EQ(full[0].rows, 7);
    g.occupied.assign(13 * 7, 0);
    EXPECT_TRUE(mergeOccupiedCells(g).empty());
    g.cols = 0;
    g.rows = 0;
    g.occupied.clear();
    EXPECT_TRUE(mergeOccupiedCells(g).empty());
}

TEST(GridRectangles, RunsMergeOnlyWhenIdentical)
{
    // Rows (bottom first): "##.", "##.", "###": the bottom row's run differs, so two rectangles.
    OccupancyGridObstacle g;
    g.cols = 3;
    g.rows = 3;
    g.occupied = {1, 1, 1, 1, 1, 0, 1, 1, 0};
    const auto rects = mergeOccupiedCells(g);
    ASSERT_EQ(rects.size(), 2u);
    expectExactCover(g, rects);
}

TEST(GridRectangles, SizeMismatchIsRejected)
{
    OccupancyGridObstacle g;
    g.cols = 4;
    g.rows = 4;
    g.occupied.assign(15, 0);
    EXPECT_THROW(mergeOccupiedCells(g), std::invalid_argument);
}
