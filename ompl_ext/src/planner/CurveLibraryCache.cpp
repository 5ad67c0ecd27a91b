#include "lastmile/ompl_ext/planner/CurveLibraryCache.h"

#include <map>
#include <mutex>
#include <tuple>

#include "lastmile/ompl_ext/curves/CurveLibraryFile.h"

namespace lastmile
{
    std::shared_ptr<const CurveLibrary> sharedCurveLibrary(const VehicleParams &vehicle, const std::string &file)
    {
        // Keyed by the fields the library depends on (width and speeds do not shape curves).
        using Key = std::tuple<double, double, double, std::string>;
        static std::mutex mutex;
        static std::map<Key, std::shared_ptr<const CurveLibrary>> cache;
        const Key key{vehicle.length, vehicle.maxCurvature, vehicle.maxCurvatureRate, file};
        std::lock_guard<std::mutex> lock(mutex);
        auto it = cache.find(key);
        if (it != cache.end())
            return it->second;
        const CurveLibraryConfig config = CurveLibraryConfig::defaultsFor(vehicle);
        auto lib = file.empty() ? std::make_shared<const CurveLibrary>(CurveLibrary::generate(vehicle, config))
                                : std::make_shared<const CurveLibrary>(loadOrGenerate(file, vehicle, config));
        cache.emplace(key, lib);
        return lib;
    }
} // namespace lastmile
