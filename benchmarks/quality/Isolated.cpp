#include "Isolated.h"

#include <csignal>
#include <cstring>
#include <iostream>

#include <sys/wait.h>
#include <unistd.h>

namespace lastmile::bench
{
    namespace
    {
        /** Writes all of \e data to \e fd; false on an error. */
        bool writeAll(int fd, const std::string &data)
        {
            std::size_t done = 0;
            while (done < data.size())
            {
                const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
                if (n < 0)
                    return false;
                done += static_cast<std::size_t>(n);
            }
            return true;
        }
    } // namespace

    bool runIsolated(const std::function<std::string()> &work, std::string &output, std::string &why)
    {
        output.clear();
        int fds[2];
        if (::pipe(fds) != 0)
        {
            why = std::string("pipe: ") + std::strerror(errno);
            return false;
        }
        std::cout.flush();
        std::cerr.flush();
        const pid_t pid = ::fork();
        if (pid < 0)
        {
            why = std::string("fork: ") + std::strerror(errno);
            ::close(fds[0]);
            ::close(fds[1]);
            return false;
        }
        if (pid == 0)
        {
            ::close(fds[0]);
            int status = 1;
            try
            {
                status = writeAll(fds[1], work()) ? 0 : 1;
            }
            catch (const std::exception &e)
            {
                std::cerr << "isolated run: " << e.what() << "\n";
            }
            ::close(fds[1]);
            std::cerr.flush();
            ::_exit(status);
        }
        ::close(fds[1]);
        char buf[65536];
        ssize_t n = 0;
        while ((n = ::read(fds[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
            if (n > 0)
                output.append(buf, static_cast<std::size_t>(n));
        ::close(fds[0]);
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
        {
        }
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
            return true;
        output.clear();
        why = WIFSIGNALED(status) ? std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                        ::strsignal(WTERMSIG(status)) + ")"
                                  : "exit status " + std::to_string(WEXITSTATUS(status));
        return false;
    }
} // namespace lastmile::bench
