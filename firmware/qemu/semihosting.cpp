#include "semihosting.hpp"

namespace rwp::fw::qemu {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysGetCmdline = 0x15;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

/// One semihosting trap: r0 = operation, r1 = parameter, result in r0.
std::uint32_t semihostCall(std::uint32_t op, const void* arg) {
    register std::uint32_t r0 asm("r0") = op;
    register const void* r1 asm("r1") = arg;
    asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

} // namespace

void semihostWrite(const char* text) { static_cast<void>(semihostCall(kSysWrite0, text)); }

void semihostWriteInt(std::int64_t value) {
    char buf[24];
    int pos = static_cast<int>(sizeof buf) - 1;
    buf[pos] = '\0';
    const bool negative = value < 0;
    // Work on the negative magnitude so INT64_MIN does not overflow.
    std::int64_t v = negative ? value : -value;
    do {
        buf[--pos] = static_cast<char>('0' - static_cast<int>(v % 10));
        v /= 10;
    } while (v != 0);
    if (negative) {
        buf[--pos] = '-';
    }
    semihostWrite(buf + pos);
}

void semihostExit(int status) {
    const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
    static_cast<void>(semihostCall(kSysExitExtended, block));
    // Only reached if the emulator does not know SYS_EXIT_EXTENDED.
    static_cast<void>(semihostCall(kSysExit, reinterpret_cast<const void*>(
        status == 0 ? kAdpStoppedApplicationExit : 0x20024U))); // ADP_Stopped_RunTimeErrorUnknown
    for (;;) {
    }
}

bool semihostCommandLine(char* buf, int size) {
    struct Block {
        char* data;
        int length;
    } block{buf, size};
    return semihostCall(kSysGetCmdline, &block) == 0;
}

} // namespace rwp::fw::qemu
