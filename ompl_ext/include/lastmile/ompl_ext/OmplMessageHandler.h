#pragma once

#include <atomic>
#include <cstdio>
#include <string>

#include <ompl/util/Console.h>

namespace lastmile
{
    /**
     * \brief An OMPL output handler that prints each message from a threshold level on as one
     * "lastmile: <level>: <message>" line, without the source file and line OMPL passes along
     * (those name the library's build tree, not anything a user can act on).
     *
     * OMPL drops messages below its global level (ompl::msg::setLogLevel) before any handler sees
     * them; install the handler with ompl::msg::useOutputHandler() and set that level no higher than
     * the threshold. Messages are written with one call each, so lines of concurrent planners do not
     * interleave within a line.
     */
    class OmplMessageHandler : public ompl::msg::OutputHandler
    {
    public:
        /** \brief Print messages of \e threshold and above to \e stream (LOG_NONE: print nothing). */
        explicit OmplMessageHandler(ompl::msg::LogLevel threshold = ompl::msg::LOG_WARN, std::FILE *stream = stderr);

        /** \brief "lastmile: <level>: <text>" when \e level reaches the threshold; \e filename and \e line unused. */
        void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override;

        /** \brief The lowest level printed. */
        ompl::msg::LogLevel getThreshold() const;

        /** \brief Print messages of \e threshold and above from now on. */
        void setThreshold(ompl::msg::LogLevel threshold);

        /** \brief "error", "warning", "info", "debug" or "developer". */
        static const char *levelName(ompl::msg::LogLevel level);

    private:
        std::atomic<int> threshold_;
        std::FILE *stream_;
    };
} // namespace lastmile
