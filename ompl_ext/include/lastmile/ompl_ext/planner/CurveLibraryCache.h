#pragma once

#include <memory>
#include <string>

#include "lastmile/core/VehicleParams.h"
#include "lastmile/ompl_ext/curves/CurveLibrary.h"

namespace lastmile
{
    /**
     * \brief The curve library of \e vehicle with CurveLibraryConfig::defaultsFor(vehicle), shared
     * process-wide: generated (about 20 ms) or, when \e file is not empty, loaded from it with
     * loadOrGenerate() (rewritten when missing or stale), once per (vehicle, file). Thread safe.
     * \throws CurveLibraryError or std::invalid_argument as loadOrGenerate() / CurveLibrary::generate()
     */
    std::shared_ptr<const CurveLibrary> sharedCurveLibrary(const VehicleParams &vehicle, const std::string &file = "");
} // namespace lastmile
