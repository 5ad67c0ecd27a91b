#pragma once

#include <functional>
#include <string>

namespace lastmile::bench
{
    /**
     * \brief Runs \e work in a child process (fork) and hands back the bytes it returns. OMPL 1.5.2's
     * AIT* and ABIT* can abort the process (a failed assertion) or crash on some problems; in a child
     * that ends one run, not the benchmark. Returns false, with \e why saying how the child ended, when
     * it did not exit normally after returning; \e output then holds nothing.
     */
    bool runIsolated(const std::function<std::string()> &work, std::string &output, std::string &why);
} // namespace lastmile::bench
