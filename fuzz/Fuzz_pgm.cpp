// The PGM reader on arbitrary bytes: it returns an image or throws std::runtime_error.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "lastmile/core/PgmImage.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try
    {
        const lastmile::PgmImage img = lastmile::parsePgm(std::string(reinterpret_cast<const char *>(data), size));
        if (img.pixels.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height))
            __builtin_trap(); // the image must hold exactly its pixels
    }
    catch (const std::runtime_error &)
    {
    }
    return 0;
}
