# A timing-only user: it asks for the timing component and must get it without OMPL or FCL, which
# are made unfindable here, so the test fails if the package still looks for them.
cmake_minimum_required(VERSION 3.25)
project(lastmile_timing_only_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_DISABLE_FIND_PACKAGE_ompl TRUE)
set(CMAKE_DISABLE_FIND_PACKAGE_fcl TRUE)

# Without OMPL the path component is reported missing, with a reason, instead of failing the configure.
find_package(lastmile 0.1 QUIET COMPONENTS ompl_ext)
if(lastmile_FOUND OR NOT lastmile_NOT_FOUND_MESSAGE MATCHES "ompl_ext needs fcl")
    message(FATAL_ERROR "ompl_ext without FCL/OMPL: found=${lastmile_FOUND}, message: ${lastmile_NOT_FOUND_MESSAGE}")
endif()
find_package(lastmile 0.1 QUIET COMPONENTS no_such_part)
if(lastmile_FOUND OR NOT lastmile_NOT_FOUND_MESSAGE MATCHES "unknown component no_such_part")
    message(FATAL_ERROR "unknown component: found=${lastmile_FOUND}, message: ${lastmile_NOT_FOUND_MESSAGE}")
endif()

find_package(lastmile 0.1 REQUIRED COMPONENTS timing)
foreach(target lastmile::ompl_ext ompl::ompl fcl)
    if(TARGET ${target})
        message(FATAL_ERROR "find_package(lastmile COMPONENTS timing) defined ${target}")
    endif()
endforeach()

add_executable(timing_only_app main.cpp)
target_link_libraries(timing_only_app PRIVATE lastmile::timing)
