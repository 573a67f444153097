#pragma once
/// FNV-1a 32-bit hash (offset basis 0x811C9DC5, prime 0x01000193), constexpr so the schema hash
/// is a compile-time constant. Used for the schema hash and the parameter-values hash.

#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

inline constexpr std::uint32_t kFnvOffsetBasis = 0x811C9DC5u;
inline constexpr std::uint32_t kFnvPrime = 0x01000193u;

/// Running FNV-1a 32 state.
class Fnv1a {
public:
    constexpr Fnv1a() = default;
    constexpr void byte(std::uint8_t b) { m_h = (m_h ^ b) * kFnvPrime; }
    constexpr void u16(std::uint16_t v) {
        byte(static_cast<std::uint8_t>(v & 0xFFu));
        byte(static_cast<std::uint8_t>(v >> 8));
    }
    constexpr void u32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            byte(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu));
        }
    }
    /// Hashes the characters of a NUL-terminated string followed by one 0x00 separator.
    constexpr void str(const char* s) {
        while (*s != '\0') {
            byte(static_cast<std::uint8_t>(*s));
            ++s;
        }
        byte(0);
    }
    constexpr void bytes(const std::uint8_t* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            byte(p[i]);
        }
    }
    [[nodiscard]] constexpr std::uint32_t value() const { return m_h; }

private:
    std::uint32_t m_h = kFnvOffsetBasis;
};

/// IEEE-754 binary32 bit pattern of a float, computed without memcpy so it is usable in constant
/// expressions (C++17 has no bit_cast). Exact for zero and normal numbers (all table values);
/// subnormals, NaN and Inf are not supported here (use floatToBits() at run time).
[[nodiscard]] constexpr std::uint32_t constexprFloatBits(float f) {
    if (f == 0.0f) {
        return 0u;
    }
    std::uint32_t sign = 0u;
    double v = static_cast<double>(f);
    if (v < 0.0) {
        sign = 0x80000000u;
        v = -v;
    }
    int exponent = 0;
    while (v >= 2.0) {
        v /= 2.0;
        ++exponent;
    }
    while (v < 1.0) {
        v *= 2.0;
        --exponent;
    }
    const auto mantissa = static_cast<std::uint32_t>((v - 1.0) * 8388608.0); // 2^23, exact
    return sign | (static_cast<std::uint32_t>(exponent + 127) << 23) | mantissa;
}

} // namespace rwp::protocol
