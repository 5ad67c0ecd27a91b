#include "CommandLine.h"

#include <cstdio>

#include "Commands.h"

namespace po = boost::program_options;

namespace lastmile::cli
{
    std::optional<int> parseCommandLine(const char *command, const std::vector<std::string> &args,
                                        const po::options_description &options,
                                        const po::positional_options_description &positional, po::variables_map &vm,
                                        const std::function<void()> &printHelp)
    {
        try
        {
            po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
            po::notify(vm);
        }
        catch (const po::error &e)
        {
            std::fprintf(stderr, "lastmile %s: %s (see 'lastmile %s --help')\n", command, e.what(), command);
            return EXIT_BAD_INPUT;
        }
        if (vm.count("help"))
        {
            printHelp();
            return EXIT_DONE;
        }
        return std::nullopt;
    }
} // namespace lastmile::cli
