cmake_minimum_required(VERSION 3.25)
project(rwpbench VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
set(RWP_REAL "double" CACHE STRING "Scalar type of core/ (double on the host, float like the Teensy)")
set_property(CACHE RWP_REAL PROPERTY STRINGS double float)
option(RWP_WERROR "Treat warnings as errors" OFF)
option(RWP_BUILD_TESTS "Build the googletest suites" ON)
option(RWP_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(RWP_BUILD_QT "Build the Qt parts (device/, ui/, app GUI, plotting)" ON)
option(RWP_BUILD_FIRMWARE_QEMU "Cross-build the firmware for QEMU mps2-an386 (needs arm-none-eabi-gcc)" ON)
option(RWP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RWP_TSAN "Build with ThreadSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Every executable of every layer lands in <build>/bin (build/bin for the default preset).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(RwpWarnings)
include(RwpData)

if(RWP_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()
if(RWP_TSAN)
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
endif()

# RWP_TARGET=teensy31 (preset teensy31, with firmware/cmake/arm-none-eabi-teensy31.cmake):
# configure only the Teensy 3.2 image (firmware/teensy/CMakeLists.txt), nothing of the host.
set(RWP_TARGET "host" CACHE STRING "host: everything for this machine; teensy31: only the Teensy 3.2 firmware image")
set_property(CACHE RWP_TARGET PROPERTY STRINGS host teensy31)
if(RWP_TARGET STREQUAL "teensy31")
    if(NOT CMAKE_CROSSCOMPILING)
        message(FATAL_ERROR "RWP_TARGET=teensy31 needs the arm-none-eabi toolchain: use "
            "cmake --preset teensy31 (toolchain file firmware/cmake/arm-none-eabi-teensy31.cmake)")
    endif()
    enable_language(C)
    enable_language(ASM)
    add_subdirectory(firmware/teensy)
    return()
elseif(NOT RWP_TARGET STREQUAL "host")
    message(FATAL_ERROR "RWP_TARGET must be host or teensy31, not '${RWP_TARGET}'")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(RWP_BUILD_QT)
    find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets SerialPort PrintSupport Test)
    find_package(QCustomPlotQt6 REQUIRED)
    # AUTOMOC is switched on per directory (device/, ui/, app/), never for core/ or firmware/
endif()

# ---------------------------------------------------------------------------
# Layers: one target per layer, dependencies strictly downward
#   rwp_core      core/      C++17 + Eigen, no Qt
#   rwp_firmware  firmware/  portable firmware application (+ host SIL, QEMU image)
#   rwp_recording, rwp_links, rwp_report, rwp_lab   device/   (device/CMakeLists.txt)
#   rwp_ui        ui/        Qt Widgets + QCustomPlot
#   rwpsim, rwpbench  app/
# ---------------------------------------------------------------------------
add_subdirectory(core)
# The data folder (cmake/RwpData.cmake): staged in <build>/share/rwp-bench, installed in
# share/rwp-bench. The translations are added by ui/ (they are compiled there).
file(GLOB RWP_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/resources/scenarios/*.json)
file(GLOB RWP_LAB_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/resources/labs/*.json)
file(GLOB RWP_HELP_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/resources/help/*.html)
rwp_add_data(scenarios FILES ${RWP_SCENARIO_FILES})
rwp_add_data(labs FILES ${RWP_LAB_FILES})
rwp_add_data(help FILES ${RWP_HELP_FILES})
# device/recording (rwp_recording) is built with or without Qt: rwpsim writes and reads
# recordings with the same code as the recorder (its Qt part only when RWP_BUILD_QT).
add_subdirectory(device/recording)
set(RWP_LAYERS firmware app)
if(RWP_BUILD_QT)
    set(RWP_LAYERS firmware device ui app) # device/ and ui/ need Qt
endif()
foreach(layer ${RWP_LAYERS})
    if(EXISTS ${CMAKE_SOURCE_DIR}/${layer}/CMakeLists.txt)
        add_subdirectory(${layer})
    endif()
endforeach()

if(RWP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(RWP_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
endif()

# The Debian package of the whole bench (./rwp package; docs/install.md).
if(RWP_BUILD_QT)
    include(RwpPackage)
endif()
