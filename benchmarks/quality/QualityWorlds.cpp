#include "QualityWorlds.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/GeneratedWorlds.h"
#include "lastmile/core/ScenarioIO.h"

#include "../ompl/BenchArgs.h"

namespace lastmile::bench
{
    bool applyWorldFlag(WorldSelection &selection, const std::string &flag, const std::string &value)
    {
        if (flag == "--disk")
            selection.disk = parseCount(flag, value, 0);
        else if (flag == "--generated")
            selection.generatedPerKind = parseCount(flag, value, 0);
        else if (flag == "--disk-first")
            selection.diskFirst = parseCount(flag, value, 1);
        else if (flag == "--generated-first")
            selection.generatedFirst = parseCount(flag, value, 1);
        else if (flag == "--scenarios")
            selection.scenarioDir = value;
        else
            return false;
        return true;
    }

    std::vector<QualityWorld> qualityWorlds(int disk, int generatedPerKind, const std::string &scenarioDir,
                                            int diskFirst, int generatedFirst)
    {
        std::vector<QualityWorld> worlds;
        for (int i = diskFirst; i < diskFirst + disk; ++i)
            worlds.push_back({"disk_world", makeDiskWorld(static_cast<std::uint64_t>(i))});
        for (GeneratedWorldKind kind : {GeneratedWorldKind::ParkingAisles, GeneratedWorldKind::Warehouse,
                                        GeneratedWorldKind::CampusGrid, GeneratedWorldKind::PolygonBuildings})
            for (int i = generatedFirst; i < generatedFirst + generatedPerKind; ++i)
                worlds.push_back({toString(kind), makeGeneratedWorld(kind, static_cast<std::uint64_t>(i))});
        if (scenarioDir.empty() || scenarioDir == "none")
            return worlds;
        if (!std::filesystem::is_directory(scenarioDir))
            throw std::invalid_argument("--scenarios: '" + scenarioDir + "' is not a folder");
        std::vector<std::filesystem::path> files;
        for (const auto &entry : std::filesystem::directory_iterator(scenarioDir))
            if (entry.is_regular_file() && entry.path().extension() == ".json")
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const auto &file : files)
        {
            Scenario sc = loadScenario(file.string());
            if (sc.vehicle.maxReverseSpeed > 0.0) // the comparison is of forward-only paths
                continue;
            sc.movingObstacles.clear();
            worlds.push_back({"scenario", std::move(sc)});
        }
        return worlds;
    }
} // namespace lastmile::bench
