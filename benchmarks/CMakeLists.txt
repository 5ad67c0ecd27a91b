# Benchmarks: Google Benchmark (and OMPL's Benchmark for planner campaigns). Build them in Release.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    message(WARNING "lastmile benchmarks are meant for Release builds (CMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})")
endif()

# lastmile_add_benchmark(NAME <name> SOURCES <files...> LIBS <targets...>)
function(lastmile_add_benchmark)
    cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark)
    lastmile_set_warnings(${ARG_NAME})
endfunction()

foreach(part curves collision timing planner ompl quality sim)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
        add_subdirectory(${part})
    endif()
endforeach()
