#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace lastmile
{
    /** \brief A JSON number as lastmile's outputs write it: null when not finite. */
    nlohmann::ordered_json jsonNumber(double value);

    /**
     * \brief \e value as JSON text in nlohmann's layout (compact when \e indent < 0, else \e indent
     * spaces per level), its strings escaped by nlohmann, its floating-point numbers in the shortest
     * form that reads back to the same double (formatRoundTrip: nlohmann's own is not always the
     * shortest), non-finite ones as null. Keys in insertion order (ordered_json).
     */
    std::string dumpJson(const nlohmann::ordered_json &value, int indent = -1);

    /**
     * \brief \e field as one CSV field (RFC 4180): as it is, or in double quotes with every quote
     * doubled when it holds a comma, a quote, a carriage return or a line feed.
     */
    std::string csvField(const std::string &field);
} // namespace lastmile
