#pragma once
/// ARM semihosting calls (bkpt 0xAB) as implemented by QEMU with
/// `-semihosting-config enable=on,target=native`. Used for test exit codes, for the
/// benchmark's report and for the command line (`-append`). Not real-time: each call traps
/// into the emulator. Never called from the control interrupt.

#include <cstdint>

namespace rwp::fw::qemu {

/// Print a NUL-terminated string on QEMU's semihosting console (SYS_WRITE0).
void semihostWrite(const char* text);

/// Print a signed decimal number (no libc formatting, no heap).
void semihostWriteInt(std::int64_t value);

/// Terminate QEMU with the given exit status (SYS_EXIT_EXTENDED with
/// ADP_Stopped_ApplicationExit; falls back to SYS_EXIT, which only knows 0 / 1).
[[noreturn]] void semihostExit(int status);

/// Copy the semihosting command line (QEMU `-append`) into buf (SYS_GET_CMDLINE).
/// @return false if semihosting has no command line (or it did not fit)
[[nodiscard]] bool semihostCommandLine(char* buf, int size);

} // namespace rwp::fw::qemu
