// The scenario reader on arbitrary text: it returns a scenario or throws ScenarioError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "lastmile/core/ScenarioIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    try
    {
        // Relative image and YAML paths resolve against the seed folder (map.pgm, map_saver.yaml).
        lastmile::parseScenario(std::string(reinterpret_cast<const char *>(data), size), "fuzz.json",
                                LASTMILE_FUZZ_SCENARIO_DIR);
    }
    catch (const lastmile::ScenarioError &)
    {
    }
    return 0;
}
