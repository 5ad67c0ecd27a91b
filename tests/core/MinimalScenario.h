#pragma once

#include <nlohmann/json.hpp>

namespace lastmile::test
{
    /** \brief The smallest valid scenario: required keys only, default car, a 60 m x 60 m world. */
    inline nlohmann::json minimalScenario()
    {
        return nlohmann::json::parse(R"({
  "format": "lastmile.scenario/1",
  "bounds": {"xmin": -20, "ymin": -20, "xmax": 40, "ymax": 40},
  "vehicle": {"length": 4.0, "width": 1.8, "max_curvature": 0.25, "max_speed": 3.0, "max_accel": 1.0},
  "start": {"x": 0, "y": 0, "theta": 0},
  "goal": {"x": 20, "y": 20, "theta": 0}
})");
    }
} // namespace lastmile::test
