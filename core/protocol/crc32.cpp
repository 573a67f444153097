#include "core/protocol/crc32.hpp"

#include <array>

namespace rwp::protocol {
namespace {

// Table of the reflected CRC of each 4-bit value: crc of nibble n = four bitwise steps.
constexpr std::array<std::uint32_t, 16> makeNibbleTable() {
    std::array<std::uint32_t, 16> t{};
    for (std::uint32_t n = 0; n < 16; ++n) {
        std::uint32_t c = n;
        for (int k = 0; k < 4; ++k) {
            c = (c & 1u) != 0 ? (c >> 1) ^ kCrc32Poly : c >> 1;
        }
        t[n] = c;
    }
    return t;
}

constexpr std::array<std::uint32_t, 16> kNibbleTable = makeNibbleTable();

} // namespace

std::uint32_t crc32Update(std::uint32_t reg, const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        reg ^= data[i];
        reg = (reg >> 4) ^ kNibbleTable[reg & 0x0Fu];
        reg = (reg >> 4) ^ kNibbleTable[reg & 0x0Fu];
    }
    return reg;
}

} // namespace rwp::protocol
