#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace lastmile::bench
{
    /** \brief Comma-separated items of \e value ("none": no items). */
    inline std::vector<std::string> splitList(const std::string &value)
    {
        std::vector<std::string> items;
        if (value == "none")
            return items;
        std::size_t start = 0;
        while (start <= value.size())
        {
            const std::size_t comma = std::min(value.find(',', start), value.size());
            items.push_back(value.substr(start, comma - start));
            start = comma + 1;
        }
        return items;
    }

    /** \brief The whole of \e value as a finite number. \throws std::invalid_argument naming \e flag */
    inline double parseNumber(const std::string &flag, const std::string &value)
    {
        std::size_t used = 0;
        double v = 0.0;
        try
        {
            v = std::stod(value, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (value.empty() || used != value.size() || !std::isfinite(v))
            throw std::invalid_argument(flag + " needs a number, got '" + value + "'");
        return v;
    }

    /** \brief \e value as a positive finite number. \throws std::invalid_argument naming \e flag */
    inline double parsePositive(const std::string &flag, const std::string &value)
    {
        double v = 0.0;
        try
        {
            v = parseNumber(flag, value);
        }
        catch (const std::invalid_argument &)
        {
        }
        if (!(v > 0.0))
            throw std::invalid_argument(flag + " needs a positive number, got '" + value + "'");
        return v;
    }

    /** \brief \e value as a whole number in [min, 100000]. \throws std::invalid_argument naming \e flag */
    inline int parseCount(const std::string &flag, const std::string &value, int min)
    {
        double v = -1.0;
        try
        {
            v = parseNumber(flag, value);
        }
        catch (const std::invalid_argument &)
        {
        }
        if (v != std::floor(v) || v < min || v > 100000)
            throw std::invalid_argument(flag + " needs a whole number >= " + std::to_string(min) + ", got '" + value +
                                        "'");
        return static_cast<int>(v);
    }
} // namespace lastmile::bench
