# Teensy 3.2 image (MK20DX256) built with Debian's arm-none-eabi-gcc against the Teensyduino
# core and the PJRC Encoder library, the same sources PlatformIO's `teensy31` environment
# compiles (firmware/teensy/platformio.ini, the user's path). Entered from the top-level
# CMakeLists.txt when RWP_TARGET=teensy31, i.e. through the preset:
#   cmake --preset teensy31 && cmake --build --preset teensy31
# -> build-teensy31/bin/rwp-fw-teensy31.elf and .hex, with the flash/RAM budget and the no-heap
# rule checked on every build (firmware/teensy/cmake/check_image.py).
#
# The third-party sources are never copied into this repository, and nothing is written next to
# them: RWP_TEENSY_CORE_DIR / RWP_TEENSY_ENCODER_DIR (cache variables or environment), else the
# snapshots in ../shared/third_party, else a PlatformIO installation.

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/teensy31_flags.cmake)
# The optimisation level and the language dialect are the ones PlatformIO uses (-O2 from the
# flags file, gnu++17), not CMake's Release defaults (-O3 -DNDEBUG, c++17).
set(CMAKE_C_FLAGS_RELEASE "")
set(CMAKE_CXX_FLAGS_RELEASE "")
set(CMAKE_CXX_EXTENSIONS ON)

# --- third-party sources ------------------------------------------------------------------
get_filename_component(RWP_SIBLING_SHARED ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

# rwp_teensy31_find(<var> <description> <marker files> CANDIDATES <dirs...> PATTERNS <globs...>)
# PATTERNS: the globs that produced some of the candidates, named in the error message.
function(rwp_teensy31_find var what markers)
    cmake_parse_arguments(ARG "" "" "CANDIDATES;PATTERNS" ${ARGN})
    set(given "${${var}}")
    if(NOT given AND DEFINED ENV{${var}})
        set(given "$ENV{${var}}")
    endif()
    if(given)
        set(candidates "${given}") # an explicit choice is used or refused, never skipped
    else()
        set(candidates ${ARG_CANDIDATES})
    endif()
    foreach(dir ${candidates})
        set(ok TRUE)
        foreach(m ${markers})
            if(NOT EXISTS "${dir}/${m}")
                set(ok FALSE)
            endif()
        endforeach()
        if(ok)
            get_filename_component(dir "${dir}" ABSOLUTE)
            set(${var} "${dir}" CACHE PATH "${what}" FORCE)
            message(STATUS "teensy31: ${what}: ${dir}")
            return()
        endif()
    endforeach()
    if(NOT given)
        list(APPEND candidates ${ARG_PATTERNS})
        list(REMOVE_DUPLICATES candidates)
    endif()
    list(JOIN candidates "\n    " searched)
    list(JOIN markers ", " marker_text)
    message(FATAL_ERROR "teensy31: ${what} not found (looked for ${marker_text} in:\n    "
        "${searched}\n  ). Set ${var} (cmake -D${var}=DIR or the environment variable), or "
        "install PlatformIO's Teensy platform (pio platform install teensy) or Teensyduino.")
endfunction()

# Last resort after PlatformIO: an Arduino IDE + Teensyduino installation (board package
# teensy, its bundled Encoder, or Encoder from the IDE's library manager).
file(GLOB RWP_PIO_ENCODER_LIBS LIST_DIRECTORIES true
    $ENV{HOME}/.platformio/lib/Encoder* ${CMAKE_CURRENT_SOURCE_DIR}/.pio/libdeps/*/Encoder*)
file(GLOB RWP_TEENSYDUINO_CORES LIST_DIRECTORIES true
    $ENV{HOME}/.arduino15/packages/teensy/hardware/avr/*/cores/teensy3)
file(GLOB RWP_TEENSYDUINO_ENCODERS LIST_DIRECTORIES true
    $ENV{HOME}/Arduino/libraries/Encoder
    $ENV{HOME}/.arduino15/packages/teensy/hardware/avr/*/libraries/Encoder)
rwp_teensy31_find(RWP_TEENSY_CORE_DIR "Teensyduino core (teensy3)"
    "Arduino.h;mk20dx128.c;mk20dx256.ld"
    CANDIDATES
        ${RWP_SIBLING_SHARED}/third_party/teensy-cores/teensy3
        $ENV{HOME}/.platformio/packages/framework-arduinoteensy/cores/teensy3
        ${RWP_TEENSYDUINO_CORES}
    PATTERNS $ENV{HOME}/.arduino15/packages/teensy/hardware/avr/*/cores/teensy3)
rwp_teensy31_find(RWP_TEENSY_ENCODER_DIR "PJRC Encoder library"
    "Encoder.h;Encoder.cpp"
    CANDIDATES
        ${RWP_SIBLING_SHARED}/third_party/Encoder
        ${RWP_PIO_ENCODER_LIBS}
        ${RWP_TEENSYDUINO_ENCODERS}
    PATTERNS $ENV{HOME}/.platformio/lib/Encoder* ${CMAKE_CURRENT_SOURCE_DIR}/.pio/libdeps/*/Encoder*
        $ENV{HOME}/Arduino/libraries/Encoder
        $ENV{HOME}/.arduino15/packages/teensy/hardware/avr/*/libraries/Encoder)

find_path(RWP_EIGEN_INCLUDE Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
    NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# --- the core + Encoder: their code, their warnings (silenced, never errors) ---------------
file(GLOB RWP_TEENSY_CORE_SOURCES CONFIGURE_DEPENDS
    ${RWP_TEENSY_CORE_DIR}/*.c ${RWP_TEENSY_CORE_DIR}/*.cpp ${RWP_TEENSY_CORE_DIR}/*.S)
add_library(rwp_teensy31_core OBJECT ${RWP_TEENSY_CORE_SOURCES} ${RWP_TEENSY_ENCODER_DIR}/Encoder.cpp)
target_include_directories(rwp_teensy31_core SYSTEM PUBLIC
    ${RWP_TEENSY_CORE_DIR} ${RWP_TEENSY_ENCODER_DIR})
target_compile_definitions(rwp_teensy31_core PUBLIC ${RWP_TEENSY31_BOARD_DEFINES} USB_SERIAL)
target_compile_options(rwp_teensy31_core PRIVATE -w
    $<$<COMPILE_LANGUAGE:CXX>:-std=${RWP_TEENSY31_PROJECT_CXX_STD} -felide-constructors>)
target_compile_options(rwp_teensy31_core PUBLIC
    $<$<COMPILE_LANGUAGE:C,CXX>:${RWP_TEENSY31_PROJECT_OPT}>
    $<$<COMPILE_LANGUAGE:CXX>:${RWP_TEENSY31_PROJECT_CXX_FLAGS}>)

# --- our sources: the portable application, core/protocol, the Teensy HAL and entry points --
file(GLOB RWP_TEENSY_OWN_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/firmware/app/*.cpp
    ${PROJECT_SOURCE_DIR}/core/protocol/*.cpp
    ${PROJECT_SOURCE_DIR}/core/runtime/*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rwp_teensy31_app OBJECT ${RWP_TEENSY_OWN_SOURCES})
target_include_directories(rwp_teensy31_app PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(rwp_teensy31_app SYSTEM PRIVATE ${RWP_EIGEN_INCLUDE})
target_compile_definitions(rwp_teensy31_app PRIVATE ${RWP_TEENSY31_PROJECT_DEFINES})
# Usage requirements of the core (its include dirs as SYSTEM, defines, -O2, -fno-rtti ...):
# an object library "linked" to another gets those, not its objects.
target_link_libraries(rwp_teensy31_app PRIVATE rwp_teensy31_core)
rwp_set_warnings(rwp_teensy31_app)
foreach(w ${RWP_TEENSY31_PROJECT_WARNINGS})
    target_compile_options(rwp_teensy31_app PRIVATE ${w})
endforeach()
# Eigen's float/ABI notes on ARM are about GCC 7 parameter passing, not our code.
target_compile_options(rwp_teensy31_app PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-psabi>)

# --- the image -------------------------------------------------------------------------------
set(RWP_TEENSY31_LD ${RWP_TEENSY_CORE_DIR}/mk20dx256.ld)
add_executable(rwp-fw-teensy31
    $<TARGET_OBJECTS:rwp_teensy31_app> $<TARGET_OBJECTS:rwp_teensy31_core>)
set_target_properties(rwp-fw-teensy31 PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${RWP_TEENSY31_LD}
    LINKER_LANGUAGE CXX)
target_link_options(rwp-fw-teensy31 PRIVATE ${RWP_TEENSY31_MCU_FLAGS} -T${RWP_TEENSY31_LD}
    -Wl,--defsym=__rtc_localtime=0 -Wl,-Map=${CMAKE_BINARY_DIR}/rwp-fw-teensy31.map)
target_link_libraries(rwp-fw-teensy31 PRIVATE m)

# Budget and no-heap check, then the .hex: runs on every build (a custom target has no output
# to be up to date), prints the figures, and fails (removing the .hex) when a check fails.
find_program(RWP_ARM_NM arm-none-eabi-nm REQUIRED)
find_program(RWP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RWP_PYTHON3)
    find_program(RWP_PYTHON3 NAMES python3 REQUIRED)
endif()
set(RWP_TEENSY31_FLASH_BUDGET 131072 CACHE STRING "teensy31: flash budget, text + data [bytes]")
set(RWP_TEENSY31_RAM_BUDGET 32768 CACHE STRING "teensy31: static RAM budget, data + bss [bytes]")
set(RWP_TEENSY31_HEX ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/rwp-fw-teensy31.hex)
add_custom_target(rwp-fw-teensy31-check ALL
    COMMAND ${RWP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_image.py
        --name rwp-fw-teensy31
        --objdump ${CMAKE_OBJDUMP} --elf $<TARGET_FILE:rwp-fw-teensy31>
        --flash-max ${RWP_TEENSY31_FLASH_BUDGET} --ram-max ${RWP_TEENSY31_RAM_BUDGET}
        --objcopy ${CMAKE_OBJCOPY} --hex ${RWP_TEENSY31_HEX}
        --nm ${RWP_ARM_NM} --objects $<TARGET_OBJECTS:rwp_teensy31_app>
    DEPENDS rwp-fw-teensy31
    BYPRODUCTS ${RWP_TEENSY31_HEX}
    COMMENT "rwp-fw-teensy31: no-heap check, size budget, .hex"
    COMMAND_EXPAND_LISTS VERBATIM)

rwp_teensy31_write_flags(${CMAKE_BINARY_DIR}/teensy31_flags.txt ${PROJECT_SOURCE_DIR}
    ${RWP_EIGEN_INCLUDE})
