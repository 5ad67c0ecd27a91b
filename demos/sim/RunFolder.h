#pragma once

#include <string>
#include <vector>

#include "lastmile/core/FileUtil.h"
#include "lastmile/core/Scenario.h"
#include "sim/Simulator.h"

namespace lastmile::sim
{
    /**
     * \brief The trajectory file's text (docs/formats.md section 2) for \e path.
     * \throws std::runtime_error naming \e path when a number is not finite (the reader would reject it)
     */
    std::string trajectoryFileContent(const std::string &path, const Trajectory &trajectory);

    /** \brief metrics.json of a run (docs/formats.md section 3, plus extra fields). */
    std::string metricsJson(const Scenario &scenario, const SimulationResult &result);

    /** \brief obstacles.csv: header "t,id,x,y,theta", one row per obstacle per step. */
    std::string obstaclesCsv(const SimulationResult &result);

    /** \brief cycles.csv: one row per cycle, "t,outcome,planning_ms,tracks,replan_attempted,reason". */
    std::string cyclesCsv(const SimulationResult &result);

    /**
     * \brief The run picture (the paper's Fig. 8, first and second rows): static obstacles, car and
     * obstacle footprints every second fading with time, the driven trace coloured by speed.
     */
    std::string runSvg(const Scenario &scenario, const SimulationResult &result);

    /**
     * \brief The speed heat map (the paper's Fig. 8, second row): static obstacles, the moving
     * obstacles' true paths (thin, dashed), the goal and the driven trace coloured by speed (polylines of
     * class 'speed-trace', one per run of rows in the same colour band) with a colour bar in m/s
     * (24 rectangles of class 'colourbar', 0 to max_speed).
     */
    std::string speedMapSvg(const Scenario &scenario, const SimulationResult &result);

    /** \brief Speed and acceleration of the driven trace against time with the vehicle's limits dashed. */
    std::string profileSvg(const Scenario &scenario, const SimulationResult &result);

    /** \brief The files writeRunFolder() writes, in its order. */
    const std::vector<std::string> &runFolderFiles();

    /**
     * \brief Add folder \e dir (created when missing) and its runFolderFiles() to \e outputs, before
     * simulating: a folder that cannot take them fails the run before its work.
     * \throws OutputError naming \e option, the path and the reason
     */
    void addRunFolder(OutputSet &outputs, const std::string &dir, const std::string &option);

    /**
     * \brief Write trace.csv, obstacles.csv, metrics.json, cycles.csv and the pictures run.svg, speed.svg
     * and profile.svg of \e dir (added by addRunFolder()) into \e outputs; they replace the old files
     * when \e outputs is committed.
     * \throws std::runtime_error naming the file
     */
    void writeRunFolder(OutputSet &outputs, const std::string &dir, const Scenario &scenario,
                        const SimulationResult &result);

    /**
     * \brief The run folder \e dir (created) on its own, all or nothing: either every file is the new one
     * or every existing file is as it was.
     * \throws std::runtime_error naming the file
     */
    void writeRunFolder(const std::string &dir, const Scenario &scenario, const SimulationResult &result);
} // namespace lastmile::sim
