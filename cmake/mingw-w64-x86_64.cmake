# Toolchain file for the Windows build of the Qt-free half (preset windows): core, the firmware
# application on its host HAL, rwpsim and their googletest suites, cross-built with Debian's
# mingw-w64 (posix threads: std::thread) and run under wine64 (CMAKE_CROSSCOMPILING_EMULATOR,
# which ctest and gtest_discover_tests use). No downloads: googletest is built from Debian's
# sources (/usr/src/googletest, package libgtest-dev), Eigen is header-only.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(RWP_MINGW_PREFIX x86_64-w64-mingw32)

find_program(RWP_MINGW_GXX ${RWP_MINGW_PREFIX}-g++-posix REQUIRED)
find_program(RWP_MINGW_GCC ${RWP_MINGW_PREFIX}-gcc-posix REQUIRED)
set(CMAKE_C_COMPILER ${RWP_MINGW_GCC})
set(CMAKE_CXX_COMPILER ${RWP_MINGW_GXX})
find_program(CMAKE_RC_COMPILER ${RWP_MINGW_PREFIX}-windres)

set(CMAKE_FIND_ROOT_PATH /usr/${RWP_MINGW_PREFIX})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Eigen is the host's headers (architecture independent).
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package (headers only)")

# printf and friends from mingw-w64's C99 implementation (%zu, %lld, %a as on Linux), not
# msvcrt's; M_PI and friends from <cmath> as glibc gives them.
set(CMAKE_C_FLAGS_INIT "-D__USE_MINGW_ANSI_STDIO=1 -D_USE_MATH_DEFINES")
set(CMAKE_CXX_FLAGS_INIT "-D__USE_MINGW_ANSI_STDIO=1 -D_USE_MATH_DEFINES")

# The runtime DLLs are linked in, so the .exe files run under wine from any folder.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static -static-libgcc -static-libstdc++")

# wine64 through cmake/wine-run.sh: quiet, with a prefix in the build tree.
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_LIST_DIR}/wine-run.sh)
