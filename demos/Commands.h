#pragma once

#include <string>
#include <vector>

namespace lastmile::cli
{
    /** \brief Exit statuses of the lastmile program (docs/formats.md). */
    enum ExitStatus : int
    {
        EXIT_DONE = 0,      ///< the job was done; outputs were written
        EXIT_NOT_DONE = 1,  ///< the job could not be done (no path, no safe timing); no output written
        EXIT_BAD_INPUT = 2, ///< bad input or usage; the message names file, key path and reason
    };

    /** \brief A subcommand: its name, a one-line summary and its entry point (args exclude the name). */
    struct Command
    {
        const char *name;
        const char *summary;
        int (*run)(const std::vector<std::string> &args);
    };

    /** \brief All subcommands, in the order --help lists them. */
    const std::vector<Command> &commands();

    int runCurves(const std::vector<std::string> &args);
    int runPlan(const std::vector<std::string> &args);
    int runSimulate(const std::vector<std::string> &args);
} // namespace lastmile::cli
