# A stand-in for a user's project: it knows lastmile only through the installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(lastmile_outside_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(lastmile 0.1 REQUIRED)
add_executable(outside_app main.cpp)
target_link_libraries(outside_app PRIVATE lastmile::ompl_ext lastmile::timing)
