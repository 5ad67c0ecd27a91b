# A stand-in for a user's project: it knows lastmile only through the installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(lastmile_outside_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

# A user who finds OMPL first keeps their OMPL_* variables: find_package(lastmile) must not change them.
find_package(ompl QUIET)
set(ompl_variables OMPL_FOUND OMPL_INCLUDE_DIR OMPL_INCLUDE_DIRS OMPL_LIBRARY_DIR OMPL_LIBRARY_DIRS OMPL_LIBRARIES
                   OMPL_VERSION)
foreach(var IN LISTS ompl_variables)
    set(before_${var} "${${var}}")
endforeach()

find_package(lastmile 0.1 REQUIRED)

foreach(var IN LISTS ompl_variables)
    if(NOT "${${var}}" STREQUAL "${before_${var}}")
        message(FATAL_ERROR "find_package(lastmile) changed ${var}:\n  before: ${before_${var}}\n  after:  ${${var}}")
    endif()
endforeach()

add_executable(outside_app main.cpp)
target_link_libraries(outside_app PRIVATE lastmile::ompl_ext lastmile::timing)
