# Toolchain file for the QEMU mps2-an386 firmware image (and any bare-metal Cortex-M4 build):
# arm-none-eabi-gcc + newlib from the Debian packages, soft float like the Teensy 3.2's
# MK20DX256 (which has no FPU). No downloads; the compiler must be on PATH.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)

find_program(RWP_ARM_GXX arm-none-eabi-g++ REQUIRED)
find_program(RWP_ARM_GCC arm-none-eabi-gcc REQUIRED)
set(CMAKE_C_COMPILER ${RWP_ARM_GCC})
set(CMAKE_CXX_COMPILER ${RWP_ARM_GXX})
set(CMAKE_ASM_COMPILER ${RWP_ARM_GCC})
find_program(CMAKE_OBJCOPY arm-none-eabi-objcopy)
find_program(CMAKE_SIZE arm-none-eabi-size)

# The compiler cannot link a program without our startup code and linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(RWP_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${RWP_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${RWP_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${RWP_MCU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${RWP_MCU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
