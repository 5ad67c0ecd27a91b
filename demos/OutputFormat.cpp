#include "OutputFormat.h"

#include <cmath>

#include "lastmile/core/FileUtil.h"

namespace lastmile
{
    namespace
    {
        /** A JSON string literal; bytes that are not UTF-8 become U+FFFD rather than an exception. */
        std::string escaped(const std::string &text)
        {
            return nlohmann::ordered_json(text).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
        }

        void dumpTo(std::string &out, const nlohmann::ordered_json &value, int indent, int depth)
        {
            const bool pretty = indent >= 0;
            const auto newline = [&](int level)
            {
                if (pretty)
                    out += '\n' + std::string(static_cast<std::size_t>(indent * level), ' ');
            };
            if (value.is_object() && !value.empty())
            {
                out += '{';
                bool first = true;
                for (const auto &[key, member] : value.items())
                {
                    out += first ? "" : ",";
                    first = false;
                    newline(depth + 1);
                    out += escaped(key) + (pretty ? ": " : ":");
                    dumpTo(out, member, indent, depth + 1);
                }
                newline(depth);
                out += '}';
            }
            else if (value.is_array() && !value.empty())
            {
                out += '[';
                for (std::size_t i = 0; i < value.size(); ++i)
                {
                    out += i ? "," : "";
                    newline(depth + 1);
                    dumpTo(out, value[i], indent, depth + 1);
                }
                newline(depth);
                out += ']';
            }
            else if (value.is_number_float())
            {
                const double v = value.get<double>();
                out += std::isfinite(v) ? formatRoundTrip(v) : "null";
            }
            else if (value.is_string())
                out += escaped(value.get_ref<const std::string &>());
            else
                out += value.dump(); // integers, booleans, null, {} and []
        }
    } // namespace

    nlohmann::ordered_json jsonNumber(double value)
    {
        return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
    }

    std::string dumpJson(const nlohmann::ordered_json &value, int indent)
    {
        std::string out;
        dumpTo(out, value, indent, 0);
        return out;
    }

    std::string csvField(const std::string &field)
    {
        if (field.find_first_of(",\"\r\n") == std::string::npos)
            return field;
        std::string out = "\"";
        for (const char c : field)
            out += c == '"' ? std::string("\"\"") : std::string(1, c);
        return out + "\"";
    }
} // namespace lastmile
