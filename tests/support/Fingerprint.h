#pragma once

// A bit-exact fingerprint of values (FNV-1a over their bytes): two results hash equal exactly when
// every value added is bitwise the same, in the same order.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lastmile::test
{
    class Fingerprint
    {
    public:
        void add(const void *data, std::size_t size)
        {
            const auto *bytes = static_cast<const unsigned char *>(data);
            for (std::size_t i = 0; i < size; ++i)
                hash_ = (hash_ ^ bytes[i]) * 1099511628211ULL;
        }
        void add(double v) { add(&v, sizeof v); }
        void add(std::uint64_t v) { add(&v, sizeof v); }
        void add(const std::vector<double> &values)
        {
            add(static_cast<std::uint64_t>(values.size()));
            for (const double v : values)
                add(v);
        }
        std::uint64_t value() const { return hash_; }

    private:
        std::uint64_t hash_{14695981039346656037ULL};
    };
} // namespace lastmile::test
