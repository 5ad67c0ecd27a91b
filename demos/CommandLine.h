#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <ompl/util/Console.h>

#include "lastmile/ompl_ext/OmplMessageHandler.h"

namespace lastmile::cli
{
    /**
     * \brief Parse a subcommand's \e args (its name excluded) into \e vm: the one place that turns
     * usage errors into "lastmile <command>: <reason>" and exit status 2, and --help into \e printHelp
     * and exit status 0.
     * \return the exit status when the command must stop here, std::nullopt when it goes on
     */
    std::optional<int> parseCommandLine(const char *command, const std::vector<std::string> &args,
                                        const boost::program_options::options_description &options,
                                        const boost::program_options::positional_options_description &positional,
                                        boost::program_options::variables_map &vm,
                                        const std::function<void()> &printHelp);

    /**
     * \brief Read \e text, the value of --seed, as a whole number in [0, \e max] into \e seed.
     * \return empty, or why it is not one: "--seed -1 is negative", "--seed 1.5 is not a whole number",
     * "--seed 18446744073709551616 is out of range (at most 4294967295)"
     */
    std::string parseSeed(const std::string &text, std::uint64_t max, std::uint64_t &seed);

    /**
     * \brief \e command's exit status from \e run, where an output that cannot be written (OutputError)
     * becomes "lastmile <command>: --out: cannot write 'PATH': REASON" and exit status 2.
     */
    int runWritingOutputs(const char *command, const std::function<int()> &run);

    /** \brief Add the --verbose switch (OMPL's messages, see OmplMessages) to \e options. */
    void addVerboseOption(boost::program_options::options_description &options, bool &verbose);

    /**
     * \brief OMPL's messages for the life of one command: through OmplMessageHandler ("lastmile: warning:
     * ...", never a source path), from LOG_INFO on when \e verbose, none otherwise. The previous handler
     * and log level are restored at the end.
     */
    class OmplMessages
    {
    public:
        explicit OmplMessages(bool verbose);
        ~OmplMessages();
        OmplMessages(const OmplMessages &) = delete;
        OmplMessages &operator=(const OmplMessages &) = delete;

    private:
        OmplMessageHandler handler_;
        ompl::msg::LogLevel previousLevel_;
    };
} // namespace lastmile::cli
