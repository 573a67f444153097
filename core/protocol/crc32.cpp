#include "core/protocol/crc32.hpp"

#include <array>

namespace rwp::protocol {
namespace {

// Byte-wise table of the reflected CRC-32: entry n = eight bitwise steps of n. 256 x 4 bytes =
// 1 KiB of const data (flash on the MCU); one lookup per byte instead of two nibble lookups,
// which halves the per-byte cost of framing (the telemetry frame is encoded in the tick).
constexpr std::array<std::uint32_t, 256> makeByteTable() {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
        std::uint32_t c = n;
        for (int k = 0; k < 8; ++k) {
            c = (c & 1u) != 0 ? (c >> 1) ^ kCrc32Poly : c >> 1;
        }
        t[n] = c;
    }
    return t;
}

constexpr std::array<std::uint32_t, 256> kByteTable = makeByteTable();
static_assert(kByteTable[1] == 0x77073096u, "reflected CRC-32 table");

} // namespace

std::uint32_t crc32Update(std::uint32_t reg, const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        reg = (reg >> 8) ^ kByteTable[(reg ^ data[i]) & 0xFFu];
    }
    return reg;
}

} // namespace rwp::protocol
