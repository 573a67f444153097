# firmware/: the portable firmware application and its three targets.
#   rwp_fw_app    portable application (firmware/app) over the HAL (firmware/hal), host build
#   rwp-fw-sil    Linux software-in-the-loop: PTY serial port + virtual plant (firmware/sil)
#   rwp-fw-qemu   launcher for the QEMU mps2-an386 image (firmware/qemu), which is cross-built
#                 with arm-none-eabi-g++ as an external project (firmware/qemu/CMakeLists.txt)
#   teensy31      the Teensy 3.2 image: PlatformIO project (firmware/teensy/platformio.ini) for
#                 users, and a CMake build of the same sources against the Teensyduino core
#                 (firmware/teensy/CMakeLists.txt), configured on its own by the preset teensy31
#                 (RWP_TARGET=teensy31), not from here

file(GLOB RWP_FW_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_library(rwp_fw_app STATIC ${RWP_FW_APP_SOURCES})
target_include_directories(rwp_fw_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_fw_app PUBLIC rwp_core_runtime rwp_core_control rwp_core_protocol rwp_core_model)
rwp_set_warnings(rwp_fw_app)
add_library(rwp::firmware ALIAS rwp_fw_app)

# --- host software-in-the-loop -------------------------------------------------------------
# Its serial port is a POSIX pseudo-terminal: not on Windows (docs/install.md; the application
# itself, rwp_fw_app, builds and is tested there over the fake HAL).
if(NOT WIN32)
    file(GLOB RWP_FW_SIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sil/*.cpp)
    add_executable(rwp-fw-sil ${RWP_FW_SIL_SOURCES})
    target_link_libraries(rwp-fw-sil PRIVATE rwp_fw_app)
    rwp_set_warnings(rwp-fw-sil)
    install(TARGETS rwp-fw-sil RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# --- QEMU mps2-an386 -----------------------------------------------------------------------
set(RWP_FW_QEMU_AVAILABLE OFF)
if(RWP_BUILD_FIRMWARE_QEMU)
    find_program(RWP_ARM_NONE_EABI_GXX arm-none-eabi-g++)
    find_program(RWP_QEMU_SYSTEM_ARM qemu-system-arm)
    if(RWP_ARM_NONE_EABI_GXX)
        set(RWP_FW_QEMU_AVAILABLE ON)
    else()
        message(STATUS "firmware: arm-none-eabi-g++ not found, QEMU image not built")
    endif()
endif()
set(RWP_FW_QEMU_AVAILABLE ${RWP_FW_QEMU_AVAILABLE} CACHE INTERNAL "QEMU firmware image is built")

if(RWP_FW_QEMU_AVAILABLE)
    include(ExternalProject)
    set(RWP_FW_QEMU_BINARY_DIR ${CMAKE_BINARY_DIR}/firmware-qemu)
    ExternalProject_Add(rwp_fw_qemu_image
        SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/qemu
        BINARY_DIR ${RWP_FW_QEMU_BINARY_DIR}
        CMAKE_GENERATOR ${CMAKE_GENERATOR}
        CMAKE_ARGS
            -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/arm-none-eabi.cmake
            -DCMAKE_BUILD_TYPE=Release
            -DRWP_ROOT=${PROJECT_SOURCE_DIR}
            -DRWP_WERROR=${RWP_WERROR}
            -DRWP_OUTPUT_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
            -DRWP_VERSION_STRING=${PROJECT_VERSION}
        BUILD_ALWAYS ON
        INSTALL_COMMAND ""
        BUILD_BYPRODUCTS
            ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/rwp-fw-qemu.elf
            ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/rwp-fw-qemu-selftest.elf
            ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/rwp-fw-qemu-bench.elf
        USES_TERMINAL_BUILD ON)

    add_executable(rwp-fw-qemu qemu/launcher/rwp_fw_qemu.cpp)
    target_compile_definitions(rwp-fw-qemu PRIVATE RWP_FW_QEMU_ELF="rwp-fw-qemu.elf")
    target_link_libraries(rwp-fw-qemu PRIVATE rwp_core_platform)
    rwp_set_warnings(rwp-fw-qemu)
    add_dependencies(rwp-fw-qemu rwp_fw_qemu_image)
    install(TARGETS rwp-fw-qemu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    # the emulated board's image is not a host program: beside the tools, off PATH
    install(FILES ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/rwp-fw-qemu.elf DESTINATION ${CMAKE_INSTALL_LIBDIR}/rwp-bench)
endif()
