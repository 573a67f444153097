# Toolchain file for the Teensy 3.2 image (CMake preset teensy31): the bare-metal Cortex-M4
# toolchain of the QEMU image, except that the Teensyduino core links with the C runtime's
# start files (its ResetHandler calls __libc_init_array, which needs crti's _init), so there is
# no -nostartfiles. The link script and the rest come from firmware/teensy/CMakeLists.txt.
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
set(CMAKE_EXE_LINKER_FLAGS_INIT "${RWP_MCU_FLAGS} --specs=nano.specs -Wl,--gc-sections")
