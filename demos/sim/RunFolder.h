#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Scenario.h"
#include "sim/Simulator.h"

namespace lastmile::sim
{
    /** \brief A JSON number in round-trip precision; "null" when not finite. */
    std::string jsonNumber(double v);

    /** \brief metrics.json of a run (docs/formats.md section 3, plus extra fields). */
    std::string metricsJson(const Scenario &scenario, const SimulationResult &result);

    /** \brief obstacles.csv: header "t,id,x,y,theta", one row per obstacle per step. */
    std::string obstaclesCsv(const SimulationResult &result);

    /** \brief cycles.csv: one row per cycle, "t,outcome,planning_ms,tracks,replan_attempted". */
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
     * \brief Why \e dir cannot take a run folder (it exists and is not a directory, or one of
     * \e files exists there as a directory), or empty. Checked before simulating, so that such a run
     * writes nothing.
     */
    std::string runFolderProblem(const std::string &dir, const std::vector<std::string> &files = runFolderFiles());

    /**
     * \brief Write trace.csv, obstacles.csv, metrics.json, cycles.csv and the pictures run.svg, speed.svg
     * and profile.svg into \e dir (created). All or nothing: when a file cannot be written, those
     * written before are removed again (and \e dir if this call created it).
     * \throws std::runtime_error naming the file
     */
    void writeRunFolder(const std::string &dir, const Scenario &scenario, const SimulationResult &result);
} // namespace lastmile::sim
