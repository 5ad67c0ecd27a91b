#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Scenario.h"

namespace lastmile::bench
{
    /** \brief A benchmark world and the family it comes from. */
    struct QualityWorld
    {
        std::string kind; ///< "disk_world", a GeneratedWorldKind's name, or "scenario" (a file)
        Scenario scenario;
    };

    /** \brief Which worlds a run uses (see qualityWorlds()). */
    struct WorldSelection
    {
        int disk{0};
        int generatedPerKind{0};
        std::string scenarioDir{"none"};
        int diskFirst{1};      ///< the first disk world's seed
        int generatedFirst{1}; ///< the first seed of every generated kind
    };

    /**
     * \brief Applies the world flags --disk N, --generated N, --disk-first SEED, --generated-first SEED
     * and --scenarios DIR|none to \e selection; false for any other flag. \throws std::invalid_argument for a bad count
     */
    bool applyWorldFlag(WorldSelection &selection, const std::string &flag, const std::string &value);

    /**
     * \brief The worlds of a path-quality run: \e disk disk worlds from seed \e diskFirst on
     * (makeDiskWorld(), start heading 0), \e generatedPerKind seeds from \e generatedFirst on of every
     * generated kind (makeGeneratedWorld()), then every
     * "*.json" scenario file directly in \e scenarioDir, by name ("" or "none": no files). Moving
     * obstacles of a file are dropped: the benchmark is the static problem.
     * \throws ScenarioError for a file that does not load, std::invalid_argument for a folder that is not one
     */
    std::vector<QualityWorld> qualityWorlds(int disk, int generatedPerKind, const std::string &scenarioDir,
                                            int diskFirst = 1, int generatedFirst = 1);

    /** \brief qualityWorlds() of a selection. */
    inline std::vector<QualityWorld> qualityWorlds(const WorldSelection &s)
    {
        return qualityWorlds(s.disk, s.generatedPerKind, s.scenarioDir, s.diskFirst, s.generatedFirst);
    }
} // namespace lastmile::bench
