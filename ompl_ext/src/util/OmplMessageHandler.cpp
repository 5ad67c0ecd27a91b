#include "lastmile/ompl_ext/OmplMessageHandler.h"

namespace lastmile
{
    OmplMessageHandler::OmplMessageHandler(ompl::msg::LogLevel threshold, std::FILE *stream)
        : threshold_(threshold), stream_(stream)
    {
    }

    void OmplMessageHandler::log(const std::string &text, ompl::msg::LogLevel level, const char * /*filename*/,
                                 int /*line*/)
    {
        if (level < getThreshold() || level >= ompl::msg::LOG_NONE)
            return;
        std::fprintf(stream_, "lastmile: %s: %s\n", levelName(level), text.c_str());
        std::fflush(stream_);
    }

    ompl::msg::LogLevel OmplMessageHandler::getThreshold() const
    {
        return static_cast<ompl::msg::LogLevel>(threshold_.load());
    }

    void OmplMessageHandler::setThreshold(ompl::msg::LogLevel threshold)
    {
        threshold_.store(threshold);
    }

    const char *OmplMessageHandler::levelName(ompl::msg::LogLevel level)
    {
        switch (level)
        {
        case ompl::msg::LOG_ERROR:
            return "error";
        case ompl::msg::LOG_WARN:
            return "warning";
        case ompl::msg::LOG_INFO:
            return "info";
        case ompl::msg::LOG_DEBUG:
            return "debug";
        default:
            return "developer";
        }
    }
} // namespace lastmile
