#include "CommandLine.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "Commands.h"
#include "lastmile/core/FileUtil.h"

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

    std::string parseSeed(const std::string &text, std::uint64_t max, std::uint64_t &seed)
    {
        const std::string what = "--seed " + text;
        const std::size_t first = !text.empty() && text[0] == '+' ? 1 : 0;
        const bool digits = text.size() > first && text.find_first_not_of("0123456789", first) == std::string::npos;
        if (!digits)
        {
            // Tell a negative number from a fraction or a word.
            char *end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            const bool number = !text.empty() && end == text.c_str() + text.size();
            if (number && (value < 0.0 || text[0] == '-'))
                return what + " is negative";
            return what + " is not a whole number";
        }
        errno = 0;
        const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE || value > max)
            return what + " is out of range (at most " + std::to_string(max) + ")";
        seed = value;
        return {};
    }

    int runWritingOutputs(const char *command, const std::function<int()> &run)
    {
        try
        {
            return run();
        }
        catch (const OutputError &e)
        {
            std::fprintf(stderr, "lastmile %s: %s\n", command, e.what());
            return EXIT_BAD_INPUT;
        }
    }

    void addVerboseOption(po::options_description &options, bool &verbose)
    {
        options.add_options()("verbose", po::bool_switch(&verbose),
                              "show OMPL's messages (\"lastmile: warning: ...\"; hidden by default)");
    }

    OmplMessages::OmplMessages(bool verbose)
        : handler_(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_NONE), previousLevel_(ompl::msg::getLogLevel())
    {
        ompl::msg::useOutputHandler(&handler_);
        ompl::msg::setLogLevel(handler_.getThreshold());
    }

    OmplMessages::~OmplMessages()
    {
        ompl::msg::setLogLevel(previousLevel_);
        ompl::msg::restorePreviousOutputHandler();
    }
} // namespace lastmile::cli
