cmake_minimum_required(VERSION 3.25)
project(lastmile VERSION 0.1.0 DESCRIPTION "Curvature-continuous path planning and safe-interval timing for low-speed driving" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LASTMILE_BUILD_TESTS "Build the test suite" ON)
option(LASTMILE_BUILD_BENCHMARKS "Build the benchmarks (meant for Release builds)" ON)
option(LASTMILE_BUILD_DEMOS "Build the lastmile command-line program and examples" ON)
option(LASTMILE_WERROR "Treat compiler warnings as errors" OFF)
option(LASTMILE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LASTMILE_SANITIZE_THREAD "Build with ThreadSanitizer (scripts/test.sh --tsan)" OFF)
option(LASTMILE_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(LASTMILE_PCH "Precompile the third-party headers (build speed only; cmake/LastmilePch.cmake)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LastmileWarnings)
include(LastmilePch)
include(LastmileLibrary)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(LASTMILE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
if(LASTMILE_SANITIZE_THREAD)
    if(LASTMILE_SANITIZE)
        message(FATAL_ERROR "LASTMILE_SANITIZE and LASTMILE_SANITIZE_THREAD cannot be combined")
    endif()
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
endif()
if(LASTMILE_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: all from Debian bookworm packages (scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED) # ordered_json
find_package(yaml-cpp 0.7 REQUIRED) # ROS map YAML files (core)
find_package(Ceres 2.0 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(Threads REQUIRED)
include(LastmileOmpl) # defines the imported target ompl::ompl
if(NOT TARGET ompl::ompl)
    message(FATAL_ERROR "OMPL 1.5 was not found (Debian: libompl-dev; scripts/install-deps.sh installs it)")
endif()

add_subdirectory(core)
foreach(dir ompl_ext timing replanning)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

if(LASTMILE_FUZZ)
    add_subdirectory(fuzz)
endif()

if(LASTMILE_BUILD_DEMOS)
    find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
    add_subdirectory(demos)
endif()

if(LASTMILE_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests)
endif()

if(LASTMILE_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    add_subdirectory(benchmarks)
endif()

# Installation and the exported CMake package: find_package(lastmile) gives lastmile::core,
# lastmile::ompl_ext, lastmile::timing and lastmile::replanning; find_package(lastmile COMPONENTS
# timing) only core and timing, without OMPL or FCL; COMPONENTS replanning brings the two it stands
# on (each library installs its own export, see LastmileLibrary.cmake).
configure_package_config_file(cmake/lastmileConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/lastmileConfig.cmake"
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lastmile)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/lastmileConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/lastmileConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/lastmileConfigVersion.cmake"
              cmake/LastmileOmpl.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lastmile)
