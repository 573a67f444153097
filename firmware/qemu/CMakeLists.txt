# Cross build of the firmware for QEMU mps2-an386 (Cortex-M4, soft float like the Teensy 3.2).
# Configured by firmware/CMakeLists.txt as an external project with
# -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake; can also be built on its own:
#   cmake -S firmware/qemu -B build-qemu -G Ninja \
#     -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake -DRWP_ROOT=$PWD
cmake_minimum_required(VERSION 3.25)
project(rwp_fw_qemu LANGUAGES C CXX ASM)

set(RWP_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "repository root")
set(RWP_OUTPUT_DIR "${CMAKE_BINARY_DIR}/bin" CACHE PATH "where the .elf images go")
option(RWP_WERROR "Treat warnings as errors" OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${RWP_OUTPUT_DIR})
# -O2: the MCU default (size/speed balance; -O3 unrolls Eigen loops into more flash).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

list(APPEND CMAKE_MODULE_PATH ${RWP_ROOT}/cmake)
include(RwpWarnings)
find_path(RWP_EIGEN_INCLUDE Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
    NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# The portable application and the MCU-safe parts of core/ it needs (control and model are
# header-only; protocol has sources). core/sim is used only through its header-only plant.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${RWP_ROOT}/firmware/app/*.cpp)
file(GLOB PROTOCOL_SOURCES CONFIGURE_DEPENDS ${RWP_ROOT}/core/protocol/*.cpp ${RWP_ROOT}/core/runtime/*.cpp)

function(rwp_mcu_flags target)
    target_include_directories(${target} PUBLIC ${RWP_ROOT})
    target_include_directories(${target} SYSTEM PUBLIC ${RWP_EIGEN_INCLUDE})
    target_compile_definitions(${target} PUBLIC RWP_REAL_TYPE=float
        RWP_VERSION_STRING="${RWP_VERSION_STRING}" EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE
        EIGEN_NO_IO EIGEN_MAX_ALIGN_BYTES=0)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-psabi>)
    rwp_set_warnings(${target})
endfunction()

# The firmware application as the Teensy would link it (no HAL, no plant, no startup):
# its size is the "firmware application" number of the issue.
add_library(rwp_fw_app_arm STATIC ${APP_SOURCES} ${PROTOCOL_SOURCES})
rwp_mcu_flags(rwp_fw_app_arm)

add_library(rwp_fw_qemu_bsp STATIC
    startup.cpp semihosting.cpp cmsdk_uart.cpp qemu_hal.cpp)
rwp_mcu_flags(rwp_fw_qemu_bsp)

set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
function(rwp_qemu_image name)
    add_executable(${name} ${ARGN})
    set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${LINKER_SCRIPT})
    rwp_mcu_flags(${name})
    # No _sbrk is provided: anything that pulls in malloc fails to link (proof of "no heap").
    target_link_options(${name} PRIVATE -T${LINKER_SCRIPT}
        -Wl,-Map=${CMAKE_BINARY_DIR}/${name}.map -Wl,--print-memory-usage)
    target_link_libraries(${name} PRIVATE rwp_fw_qemu_bsp rwp_fw_app_arm m)
    add_custom_command(TARGET ${name} POST_BUILD
        COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
endfunction()

rwp_qemu_image(rwp-fw-qemu main_app.cpp)
rwp_qemu_image(rwp-fw-qemu-selftest selftest.cpp)
rwp_qemu_image(rwp-fw-qemu-bench bench.cpp)

add_custom_target(size-report ALL
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:rwp_fw_app_arm>
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:rwp-fw-qemu> $<TARGET_FILE:rwp-fw-qemu-selftest>
        $<TARGET_FILE:rwp-fw-qemu-bench>
    DEPENDS rwp_fw_app_arm rwp-fw-qemu rwp-fw-qemu-selftest rwp-fw-qemu-bench
    COMMENT "arm-none-eabi-size of the firmware application and the QEMU images" VERBATIM)
