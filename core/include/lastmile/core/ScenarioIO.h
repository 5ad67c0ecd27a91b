#pragma once

#include <stdexcept>
#include <string>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /** \brief A scenario file that breaks the format: names the file, the key path and the reason. */
    class ScenarioError : public std::runtime_error
    {
    public:
        ScenarioError(std::string file, std::string keyPath, std::string reason);

        const std::string &file() const { return file_; }
        /** \brief For example "moving_obstacles[1].trajectory[2].t"; empty for file-level errors. */
        const std::string &keyPath() const { return keyPath_; }
        const std::string &reason() const { return reason_; }

    private:
        std::string file_;
        std::string keyPath_;
        std::string reason_;
    };

    /** \brief Read and validate a "lastmile.scenario/1" file. \throws ScenarioError */
    Scenario loadScenario(const std::string &path);

    /**
     * \brief Parse scenario JSON text. \e sourceName is used in messages and \e baseDir resolves
     * relative occupancy-grid image paths. \throws ScenarioError
     */
    Scenario parseScenario(const std::string &jsonText, const std::string &sourceName, const std::string &baseDir);

    /**
     * \brief \e scenario as "lastmile.scenario/1" JSON text that parseScenario() reads back to the same
     * scenario: numbers in shortest round-trip form, every waypoint with its resolved heading, optional
     * keys written only when they differ from their defaults (max_curvature_rate when finite,
     * max_reverse_speed when positive). For generated scenarios and run folders.
     * \throws std::invalid_argument for an occupancy grid (its image is a separate file) or a non-finite number
     */
    std::string formatScenarioJson(const Scenario &scenario);
} // namespace lastmile
