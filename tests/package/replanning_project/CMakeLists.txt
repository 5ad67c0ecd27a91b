# A robot's project: it knows lastmile only through the installed package and asks for the
# replanning component alone (which brings timing and ompl_ext with it).
cmake_minimum_required(VERSION 3.25)
project(lastmile_replanning_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(lastmile 0.1 REQUIRED COMPONENTS replanning)
foreach(target lastmile::replanning lastmile::timing lastmile::ompl_ext lastmile::core)
    if(NOT TARGET ${target})
        message(FATAL_ERROR "find_package(lastmile COMPONENTS replanning) did not define ${target}")
    endif()
endforeach()

add_executable(replanning_app main.cpp)
target_link_libraries(replanning_app PRIVATE lastmile::replanning)
