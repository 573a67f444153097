# One googletest executable per component, linking only what it tests. The app targets are
# never a test dependency. Each tests/<component>/CMakeLists.txt registers its own suites.
if(WIN32 AND CMAKE_CROSSCOMPILING)
    # preset windows: googletest built for the target from Debian's sources (libgtest-dev); its
    # CMake defines GTest::gtest and GTest::gtest_main itself
    set(RWP_GTEST_SOURCE /usr/src/googletest CACHE PATH "googletest sources (Debian libgtest-dev)")
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    add_subdirectory(${RWP_GTEST_SOURCE} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
else()
    find_package(GTest REQUIRED)
endif()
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
    if(CMAKE_CROSSCOMPILING)
        # under the emulator (wine) one process per suite, not one per test: each start costs
        # a wine process; the suite's own summary lists every test
        add_test(NAME ${name} COMMAND ${name})
        set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
    else()
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
            PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
    endif()
endfunction()

# core/ must never include Qt (nor Arduino): enforced as a test so the README's test command
# and CI both check it.
add_test(NAME core_has_no_qt_or_arduino
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/core -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoQt.cmake)

# Windows: rwpsim itself, under the emulator (wine64), finds its scenarios in the data folder
# next to it (core/platform on Windows) and runs the paper's Fig. 6 from another directory.
if(WIN32 AND TARGET rwpsim)
    add_test(NAME rwpsim_windows_run COMMAND rwpsim run --scenario paper-fig6 --json
        WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/googletest)
    set_tests_properties(rwpsim_windows_run PROPERTIES LABELS app TIMEOUT 120
        PASS_REGULAR_EXPRESSION "\"scenario\":\"paper-fig6\".*\"max_abs_alpha\":0\\.0[0-9]+")
endif()

file(GLOB children LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(RWP_QT_TEST_DIRS device ui) # only with RWP_BUILD_QT
# Not on Windows: the tools' black-box tests (Python driving PTYs and processes), the Teensy
# flag/image checks (Python on the host toolchain) and libFuzzer.
set(RWP_POSIX_TEST_DIRS app teensy fuzz)
foreach(child ${children})
    get_filename_component(child_name ${child} NAME)
    if(NOT RWP_BUILD_QT AND child_name IN_LIST RWP_QT_TEST_DIRS)
        continue()
    endif()
    if(WIN32 AND child_name IN_LIST RWP_POSIX_TEST_DIRS)
        continue()
    endif()
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
        add_subdirectory(${child})
    endif()
endforeach()
