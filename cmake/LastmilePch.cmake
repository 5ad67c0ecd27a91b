# Precompiled headers (LASTMILE_PCH): the heavy third-party headers (OMPL, Eigen, Ceres, gtest,
# nlohmann-json) are parsed once instead of once per source. Build speed only: every source still
# includes what it uses, and a build with -DLASTMILE_PCH=OFF compiles the same code. The test programs
# share two headers (below); of the libraries, ompl_ext and timing precompile their own (their many
# sources mostly parse OMPL, Eigen and Ceres), the smaller ones and core (whose time goes into code
# generation) gain nothing from it. GCC refuses a precompiled header made with other flags
# (-Winvalid-pch, an error under -Werror), so a mismatch shows at once. ccache caches these builds
# only with sloppiness=pch_defines,time_macros; without it ccache compiles them uncached.

# The C++ standard headers the project uses most; they come first in every list below.
set(LASTMILE_PCH_STD_HEADERS <algorithm> <array> <cmath> <cstdint> <functional> <limits> <memory> <random>
                             <sstream> <stdexcept> <string> <utility> <vector>)
set(LASTMILE_PCH_OMPL_HEADERS <ompl/base/SpaceInformation.h> <ompl/base/OptimizationObjective.h>
                              <ompl/geometric/SimpleSetup.h> <ompl/util/Console.h>)
set(LASTMILE_PCH_CERES_HEADERS <ceres/problem.h> <ceres/solver.h> <ceres/sized_cost_function.h>)

# lastmile_precompile_headers(<target> <headers...>): <target> precompiles the standard headers and
# <headers...> when LASTMILE_PCH is on.
function(lastmile_precompile_headers target)
    if(LASTMILE_PCH)
        target_precompile_headers(${target} PRIVATE ${LASTMILE_PCH_STD_HEADERS} ${ARGN})
    endif()
endfunction()

# lastmile_reuse_precompiled_headers(<target> <from>): <target> uses <from>'s precompiled header (same
# flags: both executables or both libraries, the same definitions where the headers read them).
function(lastmile_reuse_precompiled_headers target from)
    if(LASTMILE_PCH)
        target_precompile_headers(${target} REUSE_FROM ${from})
    endif()
endfunction()

# lastmile_links_ceres_publicly(<out> <libs...>): whether a target linking <libs...> gets Ceres' usage
# requirements (glog's definitions, which Ceres' headers read): Ceres::ceres itself or a library that
# links it PUBLIC, at any depth (a PRIVATE link of a static library is $<LINK_ONLY:...>, not followed).
function(lastmile_links_ceres_publicly out)
    set(found FALSE)
    foreach(lib IN LISTS ARGN)
        if(lib STREQUAL "Ceres::ceres")
            set(found TRUE)
        elseif(TARGET ${lib})
            get_target_property(aliased ${lib} ALIASED_TARGET)
            if(aliased)
                set(lib ${aliased})
            endif()
            get_target_property(imported ${lib} IMPORTED)
            get_target_property(deps ${lib} INTERFACE_LINK_LIBRARIES)
            if(NOT imported AND deps)
                lastmile_links_ceres_publicly(deps_link_ceres ${deps})
                if(deps_link_ceres)
                    set(found TRUE)
                endif()
            endif()
        endif()
    endforeach()
    set(${out} ${found} PARENT_SCOPE)
endfunction()

# lastmile_add_test_pch_host(<name> <libs...>): the otherwise empty executable <name> that makes a
# precompiled header for the test programs with their flags (an executable: -fPIE, not a library's
# -fPIC, must match): gtest, Eigen, nlohmann-json and OMPL's core, and Ceres' headers when <libs...>
# include Ceres::ceres.
function(lastmile_add_test_pch_host name)
    file(WRITE ${PROJECT_BINARY_DIR}/${name}.cpp "int main() { return 0; }\n")
    add_executable(${name} EXCLUDE_FROM_ALL ${PROJECT_BINARY_DIR}/${name}.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest Eigen3::Eigen nlohmann_json::nlohmann_json ompl::ompl ${ARGN})
    lastmile_set_warnings(${name})
    set(headers <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> ${LASTMILE_PCH_OMPL_HEADERS} <filesystem> <fstream> <map>)
    if("Ceres::ceres" IN_LIST ARGN)
        list(APPEND headers ${LASTMILE_PCH_CERES_HEADERS})
    endif()
    lastmile_precompile_headers(${name} ${headers})
endfunction()

# lastmile_reuse_test_pch(<target> <libs...>): the test program <target>, linking <libs...>, reuses one
# of two shared precompiled headers: with Ceres' headers if Ceres' definitions reach it, else without.
function(lastmile_reuse_test_pch target)
    if(NOT LASTMILE_PCH)
        return()
    endif()
    lastmile_links_ceres_publicly(with_ceres ${ARGN})
    if(with_ceres)
        set(host lastmile_test_pch_ceres)
        set(host_libs Ceres::ceres)
    else()
        set(host lastmile_test_pch)
        set(host_libs)
    endif()
    if(NOT TARGET ${host})
        lastmile_add_test_pch_host(${host} ${host_libs})
    endif()
    lastmile_reuse_precompiled_headers(${target} ${host})
endfunction()
