// The curve table loader on arbitrary bytes, once as they are and once with the checksum made to
// match (so that mutations reach the content checks): a table or CurveLibraryError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

namespace
{
    void parse(const std::string &bytes)
    {
        try
        {
            lastmile::parseCurveLibrary(bytes, "fuzz.bin");
        }
        catch (const lastmile::CurveLibraryError &)
        {
        }
    }
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    std::string bytes(reinterpret_cast<const char *>(data), size);
    parse(bytes);
    if (bytes.size() >= 8)
    {
        const std::uint64_t h = lastmile::curveLibraryChecksum(bytes.data(), bytes.size() - 8);
        for (int i = 0; i < 8; ++i)
            bytes[bytes.size() - 8 + i] = static_cast<char>(h >> (8 * i));
        parse(bytes);
    }
    return 0;
}
