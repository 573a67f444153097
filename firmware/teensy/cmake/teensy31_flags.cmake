# The compile flags of the Teensy 3.2 image, in one place. Used by firmware/teensy/CMakeLists.txt
# to build the image, and by tests/teensy to check that firmware/teensy/platformio.ini (the
# user's build) passes the same ones in build_flags (test teensy31_platformio_flags).
#
# RWP_TEENSY31_BOARD_*: what PlatformIO's board `teensy31` + board_build.f_cpu imply and the
#   Teensyduino core needs (PlatformIO adds these itself, so they are not in build_flags, except
#   USB_SERIAL, the USB type, which build_flags selects).
# RWP_TEENSY31_PROJECT_*: what build_flags of platformio.ini must say too.
set(RWP_TEENSY31_MCU_FLAGS -mcpu=cortex-m4 -mthumb)
set(RWP_TEENSY31_BOARD_DEFINES
    __MK20DX256__ F_CPU=72000000 LAYOUT_US_ENGLISH ARDUINO=10805 TEENSYDUINO=159)
set(RWP_TEENSY31_PROJECT_DEFINES
    USB_SERIAL RWP_REAL_TYPE=float
    EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE EIGEN_NO_IO EIGEN_MAX_ALIGN_BYTES=0)
set(RWP_TEENSY31_PROJECT_CXX_STD gnu++17)
set(RWP_TEENSY31_PROJECT_OPT -O2)
set(RWP_TEENSY31_PROJECT_CXX_FLAGS -fno-exceptions -fno-rtti)
# Diagnostics only (no effect on the code): PlatformIO gets these, the CMake build compiles our
# sources with the project's full set (rwp_set_warnings), which must include them.
set(RWP_TEENSY31_PROJECT_WARNINGS -Wall -Wextra -Wdouble-promotion)

# Flags PlatformIO's Teensy platform adds to every source that change our code and that the
# CMake build does not use: platformio.ini must list them in build_unflags.
set(RWP_TEENSY31_PIO_UNFLAGS -fsingle-precision-constant)

# rwp_teensy31_write_flags(<file> <repo root> <eigen include dir>): the flags above, one per
# line in build_flags spelling, for the comparison test.
function(rwp_teensy31_write_flags file root eigen)
    set(lines "-std=${RWP_TEENSY31_PROJECT_CXX_STD}" ${RWP_TEENSY31_PROJECT_OPT})
    foreach(d ${RWP_TEENSY31_PROJECT_DEFINES})
        list(APPEND lines "-D${d}")
    endforeach()
    list(APPEND lines "-I${root}" "-isystem ${eigen}" ${RWP_TEENSY31_PROJECT_CXX_FLAGS}
        ${RWP_TEENSY31_PROJECT_WARNINGS})
    foreach(d ${RWP_TEENSY31_BOARD_DEFINES})
        list(APPEND lines "board -D${d}")
    endforeach()
    foreach(f ${RWP_TEENSY31_PIO_UNFLAGS})
        list(APPEND lines "unflag ${f}")
    endforeach()
    list(JOIN lines "\n" text)
    file(WRITE ${file} "${text}\n")
endfunction()
