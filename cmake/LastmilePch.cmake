# Precompiled headers (LASTMILE_PCH): the libraries whose many sources mostly parse the same heavy
# third-party headers, ompl_ext (OMPL, Eigen) and timing (Ceres, Eigen), precompile them once. Build
# speed only: every source still includes what it uses, and -DLASTMILE_PCH=OFF compiles the same
# code. Elsewhere the time goes into code generation (core, the test programs, the smaller
# libraries), so a precompiled header there costs about as much as it saves. GCC refuses one made
# with other flags (-Winvalid-pch, an error under -Werror). ccache caches these sources only with
# sloppiness=pch_defines,time_macros; without it ccache compiles them uncached.

# The C++ standard headers the project uses most; they come first in every list.
set(LASTMILE_PCH_STD_HEADERS <algorithm> <array> <cmath> <cstdint> <functional> <limits> <memory> <random>
                             <sstream> <stdexcept> <string> <utility> <vector>)

# lastmile_precompile_headers(<target> <headers...>): <target> precompiles the standard headers and
# <headers...> when LASTMILE_PCH is on.
function(lastmile_precompile_headers target)
    if(LASTMILE_PCH)
        target_precompile_headers(${target} PRIVATE ${LASTMILE_PCH_STD_HEADERS} ${ARGN})
    endif()
endfunction()
