#pragma once
/// CRC-32 of every frame (docs/protocol.md, "CRC"): the IEEE 802.3 / zlib / PNG CRC.
///   width 32, reflected polynomial 0xEDB88320 (normal form 0x04C11DB7),
///   init 0xFFFFFFFF, input and output reflected, final xor 0xFFFFFFFF.
///   Check value: crc32("123456789") == 0xCBF43926.
/// Implemented with a 16-entry (nibble) table: 64 bytes of flash, two table look-ups per byte;
/// a fair middle between the bitwise loop (no table, 8 steps per byte) and a 1 KiB byte table.

#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

inline constexpr std::uint32_t kCrc32Init = 0xFFFFFFFFu;
inline constexpr std::uint32_t kCrc32XorOut = 0xFFFFFFFFu;
inline constexpr std::uint32_t kCrc32Poly = 0xEDB88320u; ///< reflected form
inline constexpr std::uint32_t kCrc32Check = 0xCBF43926u; ///< crc32("123456789")

/// Feeds bytes into a running (not yet finalized) CRC register. Start with kCrc32Init.
[[nodiscard]] std::uint32_t crc32Update(std::uint32_t reg, const std::uint8_t* data,
                                        std::size_t n);

/// CRC-32 of a complete buffer (init and final xor applied).
[[nodiscard]] inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
    return crc32Update(kCrc32Init, data, n) ^ kCrc32XorOut;
}

} // namespace rwp::protocol
