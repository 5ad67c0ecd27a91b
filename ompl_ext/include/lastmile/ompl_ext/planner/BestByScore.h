#pragma once

#include <cstddef>
#include <limits>

#include "lastmile/ompl_ext/curves/CurveLibrary.h"

namespace lastmile
{
    /** \brief The item a search by score chose and its score (the search's \e none and bound when none was chosen). */
    template <typename Item>
    struct ScoredItem
    {
        Item item;
        double score;
    };

    /** \brief \e none with score +infinity: a search by score that has chosen nothing yet. */
    template <typename Item>
    ScoredItem<Item> nothingChosen(Item none)
    {
        return {none, std::numeric_limits<double>::infinity()};
    }

    /**
     * \brief The item of \e items whose \e score is smallest and below \e best's score (the first one
     * among equal scores), else \e best. An item scored +infinity (or NaN) is never chosen: that is how a
     * score rejects one.
     */
    template <typename Item, typename Items, typename Score>
    ScoredItem<Item> bestByScore(const Items &items, ScoredItem<Item> best, Score score)
    {
        for (const auto &item : items)
        {
            const double s = score(item);
            if (s < best.score)
                best = {item, s};
        }
        return best;
    }

    namespace detail
    {
        /** The indices [first, last) as a range-for sequence. */
        struct IndexSequence
        {
            struct Iterator
            {
                std::size_t i;
                std::size_t operator*() const { return i; }
                Iterator &operator++()
                {
                    ++i;
                    return *this;
                }
                bool operator!=(const Iterator &o) const { return i != o.i; }
            };
            std::size_t first, last;
            Iterator begin() const { return {first}; }
            Iterator end() const { return {last}; }
        };
    } // namespace detail

    /** \brief bestByScore() over the library entries of \e range (their indices). */
    template <typename Score>
    ScoredItem<std::size_t> bestEntryByScore(const CurveEntryRange &range, ScoredItem<std::size_t> best, Score score)
    {
        return bestByScore(detail::IndexSequence{range.begin, range.end}, best, score);
    }
} // namespace lastmile
