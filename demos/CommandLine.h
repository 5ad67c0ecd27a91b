#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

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
} // namespace lastmile::cli
