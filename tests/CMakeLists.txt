include(LastmileTesting)

# The independent trajectory judge the component tests share, and its own tests.
add_library(lastmile_test_support STATIC support/TrajectoryJudge.cpp)
target_include_directories(lastmile_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lastmile_test_support PUBLIC lastmile::core)
lastmile_set_warnings(lastmile_test_support)
lastmile_add_gtest(NAME test_support SOURCES support/TrajectoryJudgeTest.cpp LIBS lastmile_test_support LABELS support)

# Each component's tests live in their own folder.
foreach(dir core ompl_ext timing cli benchmark sim replanning)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

# An outside CMake project built against the installed package (find_package(lastmile)).
# Skipped in sanitizer builds: the installed static libraries would carry sanitizer references.
if(NOT LASTMILE_SANITIZE AND NOT LASTMILE_SANITIZE_THREAD)
    add_test(NAME package.find_package_outside_project
             COMMAND ${CMAKE_COMMAND} -DLASTMILE_BUILD_DIR=${PROJECT_BINARY_DIR}
                     -DPACKAGE_TEST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/RunPackageTest.cmake)
    set_tests_properties(package.find_package_outside_project PROPERTIES LABELS "package" TIMEOUT 900 COST 30)
endif()

# Style: every C++ source is what clang-format makes of it with the checked-in .clang-format.
find_program(LASTMILE_CLANG_FORMAT clang-format)
if(LASTMILE_CLANG_FORMAT AND NOT LASTMILE_SANITIZE AND NOT LASTMILE_SANITIZE_THREAD)
    add_test(NAME style.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
    set_tests_properties(style.clang_format PROPERTIES LABELS "style")
endif()
