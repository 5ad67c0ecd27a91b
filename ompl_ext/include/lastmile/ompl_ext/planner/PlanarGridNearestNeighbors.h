#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

namespace lastmile
{
    /**
     * \brief Exact nearest neighbours of points in the plane, on a hashed grid of square cells (any
     * extent, no bounds needed).
     *
     * Distances are Euclidean between the positions that the position function gives, computed as
     * sqrt(dx * dx + dy * dy); the distance function of ompl::NearestNeighbors is not used. Results
     * are sorted by distance and ties come in insertion order, so a query's answer depends only on
     * what was added and in which order (not on addresses or randomness, unlike GNAT's tie-breaking).
     * nearestR() includes elements at exactly the radius, as OMPL's structures do.
     *
     * Why: CurveBiRRT's queries are planar (its distance is the Euclidean one of the node positions)
     * and its connection query returns every node within the connection radius; GNAT's metric-tree
     * bookkeeping and its result heap were about half of the planner's time in dense trees.
     * A query touches the cells that can hold an answer (looked up in a dense array over the occupied
     * box while that is not much larger than the element count, else in the hash map); when that would
     * be more cells than there are elements, it scans all elements instead, so a sparse structure in a
     * large world stays cheap.
     */
    template <typename T>
    class PlanarGridNearestNeighbors : public ompl::NearestNeighbors<T>
    {
    public:
        using PositionFunction = std::function<std::pair<double, double>(const T &)>;

        /** \throws ompl::Exception unless \e cellSize is positive and finite and \e position is set */
        PlanarGridNearestNeighbors(double cellSize, PositionFunction position)
            : cellSize_(cellSize), position_(std::move(position))
        {
            if (!std::isfinite(cellSize) || !(cellSize > 0.0) || !position_)
                throw ompl::Exception("PlanarGridNearestNeighbors",
                                      "needs a positive cell size and a position function");
        }

        bool reportsSortedResults() const override { return true; }

        void clear() override
        {
            cells_.clear();
            dense_.clear();
            denseW_ = denseH_ = 0;
            size_ = 0;
            nextOrder_ = 0;
        }

        void add(const T &data) override
        {
            const auto [x, y] = position_(data);
            const std::int64_t ix = cellIndex(x), iy = cellIndex(y);
            std::vector<Entry> &cell = cells_[key(ix, iy)];
            cell.push_back(Entry{x, y, nextOrder_++, data});
            if (size_ == 0)
            {
                minX_ = maxX_ = ix;
                minY_ = maxY_ = iy;
            }
            minX_ = std::min(minX_, ix);
            maxX_ = std::max(maxX_, ix);
            minY_ = std::min(minY_, iy);
            maxY_ = std::max(maxY_, iy);
            ++size_;
            if (cell.size() == 1)
                indexNewCell(ix, iy, cell);
        }

        bool remove(const T &data) override
        {
            const auto [x, y] = position_(data);
            const auto it = cells_.find(key(cellIndex(x), cellIndex(y)));
            if (it == cells_.end())
                return false;
            std::vector<Entry> &cell = it->second;
            const auto e = std::find_if(cell.begin(), cell.end(), [&](const Entry &en) { return en.data == data; });
            if (e == cell.end())
                return false;
            cell.erase(e);
            if (cell.empty())
            {
                if (inDenseBox(cellIndex(x), cellIndex(y)))
                    dense_[denseIndex(cellIndex(x), cellIndex(y))] = nullptr;
                cells_.erase(it);
            }
            --size_;
            return true;
        }

        /** \throws ompl::Exception when the structure is empty (as OMPL's structures do) */
        T nearest(const T &data) const override
        {
            std::vector<T> nbh;
            nearestK(data, 1, nbh);
            if (nbh.empty())
                throw ompl::Exception("No elements found in nearest neighbors data structure");
            return nbh.front();
        }

        void nearestK(const T &data, std::size_t k, std::vector<T> &nbh) const override
        {
            nbh.clear();
            if (k == 0 || size_ == 0)
                return;
            const auto [qx, qy] = position_(data);
            std::vector<Found> &found = scratch();
            const std::int64_t cx = cellIndex(qx), cy = cellIndex(qy);
            // Rings nearer than the occupied cells' box are empty: start at the first that reaches it, and
            // visit only the ring's cells inside the box. Once the cells visited would outnumber the
            // elements, one scan of all elements is cheaper (a sparse structure, a far query).
            const std::int64_t r0 = std::max({std::int64_t{0}, minX_ - cx, cx - maxX_, minY_ - cy, cy - maxY_});
            std::size_t seen = 0, visited = 0;
            for (std::int64_t r = r0;; ++r)
            {
                const std::int64_t xa = std::max(cx - r, minX_), xb = std::min(cx + r, maxX_);
                const std::int64_t ya = std::max(cy - r, minY_), yb = std::min(cy + r, maxY_);
                const std::size_t ringCells = r == 0 ? 1 : static_cast<std::size_t>(8 * r);
                if (visited + std::min(ringCells, static_cast<std::size_t>((xb - xa + 1) * (yb - ya + 1))) > size_)
                {
                    found.clear();
                    scanAll(qx, qy, found);
                    break;
                }
                for (std::int64_t ix = xa; ix <= xb; ++ix)
                {
                    if (ix == cx - r || ix == cx + r)
                        for (std::int64_t iy = ya; iy <= yb; ++iy)
                            seen += collect(ix, iy, qx, qy, std::numeric_limits<double>::infinity(), found, visited);
                    else
                        for (const std::int64_t iy : {cy - r, cy + r})
                            if (iy >= ya && iy <= yb)
                                seen +=
                                    collect(ix, iy, qx, qy, std::numeric_limits<double>::infinity(), found, visited);
                }
                // Every element outside rings 0..r lies beyond an edge of their box on a side where occupied
                // cells remain, so at least r cells away (strictly closer needed: an unseen element at the
                // same distance may come first in insertion order): done when k found ones are closer than
                // that, and the answer is among those.
                if (found.size() >= k)
                {
                    const double reach = unseenReach(qx, qy, cx, cy, r);
                    // (Reordering the candidates is harmless: the answer is sorted by distance, then insertion.)
                    const auto within = std::partition(found.begin(), found.end(),
                                                       [reach](const Found &f) { return f.distance < reach; });
                    if (static_cast<std::size_t>(within - found.begin()) >= k)
                    {
                        found.erase(within, found.end());
                        break;
                    }
                }
                if (seen == size_)
                    break;
            }
            const std::size_t n = std::min(k, found.size());
            std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(n), found.end(), closer);
            nbh.reserve(n);
            for (std::size_t i = 0; i < n; ++i)
                nbh.push_back(found[i].entry->data);
        }

        void nearestR(const T &data, double radius, std::vector<T> &nbh) const override
        {
            nearestR(data, radius, nbh, [](const T &) { return true; });
        }

        /**
         * \brief nearestR() restricted to the elements for which \e keep(element) is true. The test is made
         * before the results are sorted, so a query that keeps few of many elements costs little more than
         * the scan; the kept elements come in the order nearestR() would give them. \e keep must not query
         * a structure of this type (the candidates are in a buffer of the thread's, shared by all queries).
         */
        template <typename Keep>
        void nearestR(const T &data, double radius, std::vector<T> &nbh, Keep keep) const
        {
            nbh.clear();
            if (size_ == 0 || !(radius >= 0.0))
                return;
            const auto [qx, qy] = position_(data);
            std::vector<Found> &found = scratch();
            const std::int64_t x0 = std::max(cellIndex(qx - radius), minX_),
                               x1 = std::min(cellIndex(qx + radius), maxX_);
            const std::int64_t y0 = std::max(cellIndex(qy - radius), minY_),
                               y1 = std::min(cellIndex(qy + radius), maxY_);
            std::size_t visited = 0;
            if (x0 > x1 || y0 > y1)
                return;
            if (static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1) > static_cast<double>(size_))
                scanAll(qx, qy, found, radius);
            else
                for (std::int64_t ix = x0; ix <= x1; ++ix)
                    for (std::int64_t iy = y0; iy <= y1; ++iy)
                        collect(ix, iy, qx, qy, radius, found, visited);
            found.erase(
                std::remove_if(found.begin(), found.end(), [&](const Found &f) { return !keep(f.entry->data); }),
                found.end());
            std::sort(found.begin(), found.end(), closer);
            nbh.reserve(found.size());
            for (const Found &f : found)
                nbh.push_back(f.entry->data);
        }

        std::size_t size() const override { return size_; }

        /** \brief All elements, in insertion order. */
        void list(std::vector<T> &data) const override
        {
            std::vector<const Entry *> all;
            all.reserve(size_);
            for (const auto &cell : cells_)
                for (const Entry &e : cell.second)
                    all.push_back(&e);
            std::sort(all.begin(), all.end(), [](const Entry *a, const Entry *b) { return a->order < b->order; });
            data.clear();
            data.reserve(all.size());
            for (const Entry *e : all)
                data.push_back(e->data);
        }

        double cellSize() const { return cellSize_; }

    private:
        struct Entry
        {
            double x, y;
            std::uint64_t order; ///< insertion number: breaks distance ties
            T data;
        };
        struct Found
        {
            double distance;
            const Entry *entry;
        };
        struct Closer
        {
            bool operator()(const Found &a, const Found &b) const
            {
                return a.distance < b.distance || (a.distance == b.distance && a.entry->order < b.entry->order);
            }
        };
        static constexpr Closer closer{};

        /** \brief An empty buffer for a query's candidates, one per thread, kept between queries (no allocation). */
        static std::vector<Found> &scratch()
        {
            thread_local std::vector<Found> found;
            found.clear();
            return found;
        }

        std::int64_t cellIndex(double v) const
        {
            // Clamped so that far-away or non-finite coordinates still map to a cell (and keys do not overflow).
            const double c = std::floor(v / cellSize_);
            return c >= 1e9 ? 1000000000 : (c <= -1e9 ? -1000000000 : (c == c ? static_cast<std::int64_t>(c) : 0));
        }
        static std::int64_t key(std::int64_t ix, std::int64_t iy) { return ix * 4000000001LL + iy; }
        /**
         * \brief A lower bound on the distance from (qx, qy), in cell (cx, cy), to any element outside the
         * rings 0..r: the nearest edge of the rings' box beyond which occupied cells remain (less a rounding
         * allowance), and never below r cells.
         */
        double unseenReach(double qx, double qy, std::int64_t cx, std::int64_t cy, std::int64_t r) const
        {
            double edge = std::numeric_limits<double>::infinity();
            if (cx - r > minX_)
                edge = std::min(edge, qx - static_cast<double>(cx - r) * cellSize_);
            if (cx + r < maxX_)
                edge = std::min(edge, static_cast<double>(cx + r + 1) * cellSize_ - qx);
            if (cy - r > minY_)
                edge = std::min(edge, qy - static_cast<double>(cy - r) * cellSize_);
            if (cy + r < maxY_)
                edge = std::min(edge, static_cast<double>(cy + r + 1) * cellSize_ - qy);
            const double slack = 1e-9 * (1.0 + std::abs(qx) + std::abs(qy) + cellSize_);
            return std::max(static_cast<double>(r) * cellSize_, edge - slack);
        }
        static double planarDistance(double qx, double qy, const Entry &e)
        {
            const double dx = qx - e.x, dy = qy - e.y;
            return std::sqrt(dx * dx + dy * dy);
        }
        /** \brief Adds the entries of cell (ix, iy) within \e radius to \e found; returns the cell's size. */
        std::size_t collect(std::int64_t ix, std::int64_t iy, double qx, double qy, double radius,
                            std::vector<Found> &found, std::size_t &visited) const
        {
            ++visited;
            const std::vector<Entry> *cell = cellAt(ix, iy);
            if (!cell)
                return 0;
            for (const Entry &e : *cell)
            {
                const double d = planarDistance(qx, qy, e);
                if (d <= radius)
                    found.push_back(Found{d, &e});
            }
            return cell->size();
        }
        void scanAll(double qx, double qy, std::vector<Found> &found,
                     double radius = std::numeric_limits<double>::infinity()) const
        {
            for (const auto &cell : cells_)
                for (const Entry &e : cell.second)
                {
                    const double d = planarDistance(qx, qy, e);
                    if (d <= radius)
                        found.push_back(Found{d, &e});
                }
        }

        /** \brief The cell (ix, iy), or nullptr when empty. */
        const std::vector<Entry> *cellAt(std::int64_t ix, std::int64_t iy) const
        {
            if (denseW_ > 0) // the dense box holds every occupied cell
                return inDenseBox(ix, iy) ? dense_[denseIndex(ix, iy)] : nullptr;
            const auto it = cells_.find(key(ix, iy));
            return it == cells_.end() ? nullptr : &it->second;
        }
        bool inDenseBox(std::int64_t ix, std::int64_t iy) const
        {
            return ix >= denseX0_ && ix < denseX0_ + denseW_ && iy >= denseY0_ && iy < denseY0_ + denseH_;
        }
        std::size_t denseIndex(std::int64_t ix, std::int64_t iy) const
        {
            return static_cast<std::size_t>((ix - denseX0_) * denseH_ + (iy - denseY0_));
        }
        /**
         * \brief Records the new cell (ix, iy) in the dense box, which is regrown (with a margin) to hold it
         * while it stays small next to the element count; beyond that, lookups go to the hash map.
         */
        void indexNewCell(std::int64_t ix, std::int64_t iy, const std::vector<Entry> &cell)
        {
            if (denseW_ > 0 && inDenseBox(ix, iy))
            {
                dense_[denseIndex(ix, iy)] = &cell;
                return;
            }
            const std::int64_t x0 = minX_ - DENSE_MARGIN, y0 = minY_ - DENSE_MARGIN;
            const std::int64_t w = maxX_ - minX_ + 1 + 2 * DENSE_MARGIN, h = maxY_ - minY_ + 1 + 2 * DENSE_MARGIN;
            if (static_cast<double>(w) * static_cast<double>(h) >
                static_cast<double>(DENSE_CELLS_PER_ELEMENT * size_ + DENSE_MIN_CELLS))
            {
                dense_.clear();
                denseW_ = denseH_ = 0;
                return;
            }
            denseX0_ = x0;
            denseY0_ = y0;
            denseW_ = w;
            denseH_ = h;
            dense_.assign(static_cast<std::size_t>(w * h), nullptr);
            for (const auto &c : cells_)
            {
                const Entry &e = c.second.front();
                dense_[denseIndex(cellIndex(e.x), cellIndex(e.y))] = &c.second;
            }
        }

        /** Cells added around the occupied box when the dense box is regrown. */
        static constexpr std::int64_t DENSE_MARGIN = 8;
        /** The dense box is used while it has at most this many cells per element (plus DENSE_MIN_CELLS). */
        static constexpr std::size_t DENSE_CELLS_PER_ELEMENT = 64;
        static constexpr std::size_t DENSE_MIN_CELLS = 4096;

        double cellSize_;
        PositionFunction position_;
        std::unordered_map<std::int64_t, std::vector<Entry>> cells_;
        std::size_t size_{0};
        std::uint64_t nextOrder_{0};
        std::int64_t minX_{0}, maxX_{0}, minY_{0}, maxY_{0}; ///< box of the occupied cells (not shrunk by remove())
        /** Cell pointers (nullptr: empty) over a box holding every occupied cell; unused while denseW_ is 0. */
        std::vector<const std::vector<Entry> *> dense_;
        std::int64_t denseX0_{0}, denseY0_{0}, denseW_{0}, denseH_{0};
    };
} // namespace lastmile
