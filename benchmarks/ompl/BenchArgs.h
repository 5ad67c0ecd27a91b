#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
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

    /**
     * \brief Calls \e apply(flag, value) for every "--flag value" pair of the command line, in order.
     * \throws std::invalid_argument for a flag without a value or one \e apply does not know (returns
     * false), and with an empty message for --help or -h
     */
    inline void parseFlags(int argc, char **argv,
                           const std::function<bool(const std::string &flag, const std::string &value)> &apply)
    {
        const std::vector<std::string> args(argv + 1, argv + argc);
        for (std::size_t i = 0; i < args.size(); ++i)
        {
            const std::string &a = args[i];
            if (a == "--help" || a == "-h")
                throw std::invalid_argument("");
            if (i + 1 >= args.size())
                throw std::invalid_argument("unknown option or missing value: '" + a + "'");
            if (!apply(a, args[++i]))
                throw std::invalid_argument("unknown option '" + a + "'");
        }
    }

    /**
     * \brief A benchmark program's main(): \e parse (a std::invalid_argument prints its message and
     * \e usage and exits 2, an empty one, --help, prints the usage and exits 0), then \e run (its
     * status; a std::exception prints "<program>: <what>" and exits 1).
     */
    inline int benchMain(const std::string &program, const std::string &usage, const std::function<void()> &parse,
                         const std::function<int()> &run)
    {
        try
        {
            parse();
        }
        catch (const std::invalid_argument &e)
        {
            if (*e.what())
                std::cerr << program << ": " << e.what() << "\n";
            std::cerr << usage;
            return *e.what() ? 2 : 0;
        }
        try
        {
            return run();
        }
        catch (const std::exception &e)
        {
            std::cerr << program << ": " << e.what() << "\n";
            return 1;
        }
    }
} // namespace lastmile::bench
