# One googletest executable per component, linking only what it tests. The app targets are
# never a test dependency. Each tests/<component>/CMakeLists.txt registers its own suites.
find_package(GTest REQUIRED)
include(GoogleTest)

# rwp_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [TIMEOUT s])
function(rwp_add_gtest name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE RWP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        RWP_BINARY_DIR="${PROJECT_BINARY_DIR}")
    rwp_set_warnings(${name})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 300)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

# core/ must never include Qt (nor Arduino): enforced as a test so the README's test command
# and CI both check it.
add_test(NAME core_has_no_qt_or_arduino
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/core -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoQt.cmake)

file(GLOB children LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(RWP_QT_TEST_DIRS device ui) # only with RWP_BUILD_QT
foreach(child ${children})
    get_filename_component(child_name ${child} NAME)
    if(NOT RWP_BUILD_QT AND child_name IN_LIST RWP_QT_TEST_DIRS)
        continue()
    endif()
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
        add_subdirectory(${child})
    endif()
endforeach()
