include(LastmileTesting)

# Each component's tests live in their own folder.
foreach(dir core ompl_ext timing cli benchmark sim)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

# An outside CMake project built against the installed package (find_package(lastmile)).
# Skipped in sanitizer builds: the installed static libraries would carry sanitizer references.
if(NOT LASTMILE_SANITIZE)
    add_test(NAME package.find_package_outside_project
             COMMAND ${CMAKE_COMMAND} -DLASTMILE_BUILD_DIR=${PROJECT_BINARY_DIR}
                     -DPACKAGE_TEST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/RunPackageTest.cmake)
    set_tests_properties(package.find_package_outside_project PROPERTIES LABELS "package" TIMEOUT 900)
endif()
