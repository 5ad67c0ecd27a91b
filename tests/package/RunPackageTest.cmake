# Installs the built lastmile into a scratch prefix, then configures, builds and runs an outside
# project that only knows find_package(lastmile), a timing-only one that must not need OMPL or FCL,
# and a robot's project that drives the replanning loop. Run by CTest with -P.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run_step what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
    endif()
    message(STATUS "${what}: ok")
    if(what MATCHES "^run")
        message(STATUS "${out}")
    endif()
endfunction()

run_step("install" ${CMAKE_COMMAND} --install "${LASTMILE_BUILD_DIR}" --prefix "${prefix}")
run_step("configure outside project" ${CMAKE_COMMAND} -S "${PACKAGE_TEST_SOURCE}/outside_project"
         -B "${WORK_DIR}/build" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run_step("build outside project" ${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j2)
run_step("run outside project" "${WORK_DIR}/build/outside_app")
# The timing component alone, with OMPL and FCL unfindable.
run_step("configure timing-only project" ${CMAKE_COMMAND} -S "${PACKAGE_TEST_SOURCE}/timing_only_project"
         -B "${WORK_DIR}/build_timing" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run_step("build timing-only project" ${CMAKE_COMMAND} --build "${WORK_DIR}/build_timing" -j2)
run_step("run timing-only project" "${WORK_DIR}/build_timing/timing_only_app")
# The replanning component alone: a robot driving the loop with its own detections.
run_step("configure replanning project" ${CMAKE_COMMAND} -S "${PACKAGE_TEST_SOURCE}/replanning_project"
         -B "${WORK_DIR}/build_replanning" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run_step("build replanning project" ${CMAKE_COMMAND} --build "${WORK_DIR}/build_replanning" -j2)
run_step("run replanning project" "${WORK_DIR}/build_replanning/replanning_app")
