// The ROS map YAML reader on arbitrary text: it returns the map keys or throws RosMapYamlError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "lastmile/core/RosMapYaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try
    {
        const lastmile::RosMapYaml map =
            lastmile::parseRosMapYaml(std::string(reinterpret_cast<const char *>(data), size));
        if (!(map.resolution > 0.0) || !std::isfinite(map.yaw) || map.image.empty() ||
            !(map.freeThresh <= map.occupiedThresh))
            __builtin_trap(); // accepted values must obey the documented rules
    }
    catch (const lastmile::RosMapYamlError &)
    {
    }
    return 0;
}
