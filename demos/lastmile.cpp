// The lastmile command-line program: `lastmile <command> [options]`.
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "Commands.h"

namespace lastmile::cli
{
    const std::vector<Command> &commands()
    {
        static const std::vector<Command> all = {
            {"curves", "generate, export and draw the cubic-curvature curve library", &runCurves},
            {"plan", "plan a scenario (or the paper disk world) with CurveBiRRT, write a timed trajectory", &runPlan},
            {"simulate", "drive a dynamic scenario in closed loop (tracking, 10 Hz replanning), write the run folder",
             &runSimulate},
        };
        return all;
    }
} // namespace lastmile::cli

namespace
{
    void printUsage(std::FILE *out)
    {
        std::fprintf(out, "usage: lastmile <command> [options]\n\n"
                          "Curvature-continuous path planning and safe-interval timing for low-speed driving.\n\n"
                          "commands:\n");
        for (const auto &c : lastmile::cli::commands())
            std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
        std::fprintf(out, "\n'lastmile <command> --help' describes a command's options.\n"
                          "exit status: 0 done, 1 job could not be done, 2 bad input or usage\n");
    }
} // namespace

int main(int argc, char **argv)
{
    using namespace lastmile::cli;
    if (argc < 2)
    {
        printUsage(stderr);
        return EXIT_BAD_INPUT;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help")
    {
        printUsage(stdout);
        return EXIT_DONE;
    }
    const std::vector<std::string> args(argv + 2, argv + argc);
    for (const auto &c : commands())
    {
        if (name != c.name)
            continue;
        try
        {
            return c.run(args);
        }
        catch (const std::bad_alloc &)
        {
            // Not bad input: the machine ran out of memory for a valid one (e.g. a huge unmergeable grid).
            std::fprintf(stderr, "lastmile %s: out of memory\n", c.name);
            return EXIT_NOT_DONE;
        }
        catch (const std::exception &e)
        {
            std::fprintf(stderr, "lastmile %s: error: %s\n", c.name, e.what());
            return EXIT_BAD_INPUT;
        }
    }
    std::fprintf(stderr, "lastmile: unknown command '%s'\n\n", name.c_str());
    printUsage(stderr);
    return EXIT_BAD_INPUT;
}
