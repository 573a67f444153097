#pragma once
/// Little-endian byte access for the wire layouts (docs/protocol.md). Every multi-byte field on
/// the wire is little-endian; floats are IEEE-754 binary32 carried as their bit pattern.
/// Header-only, allocation-free, no exceptions: compiled unchanged by host and firmware.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace rwp::protocol {

/// Bit pattern of an IEEE-754 binary32 value.
[[nodiscard]] inline std::uint32_t floatToBits(float value) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
}

/// IEEE-754 binary32 value of a bit pattern.
[[nodiscard]] inline float bitsToFloat(std::uint32_t bits) {
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

/// True when the value is neither NaN nor +-Inf. Works on the bit pattern, so it stays correct
/// under -ffast-math (which may fold std::isfinite to true).
[[nodiscard]] inline bool isFiniteFloat(float value) {
    return (floatToBits(value) & 0x7F800000u) != 0x7F800000u;
}

/// Sequential little-endian writer into a caller-supplied buffer. Any write that does not fit
/// sets the overflow flag and writes nothing; check ok() once at the end.
class ByteWriter {
public:
    ByteWriter(std::uint8_t* buffer, std::size_t capacity) : m_buf(buffer), m_cap(capacity) {}

    void u8(std::uint8_t v) {
        if (reserve(1)) {
            m_buf[m_pos++] = v;
        }
    }
    void u16(std::uint16_t v) {
        if (reserve(2)) {
            m_buf[m_pos++] = static_cast<std::uint8_t>(v & 0xFFu);
            m_buf[m_pos++] = static_cast<std::uint8_t>(v >> 8);
        }
    }
    void u32(std::uint32_t v) {
        if (reserve(4)) {
            for (int i = 0; i < 4; ++i) {
                m_buf[m_pos++] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
            }
        }
    }
    void u64(std::uint64_t v) {
        if (reserve(8)) {
            for (int i = 0; i < 8; ++i) {
                m_buf[m_pos++] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
            }
        }
    }
    void f32(float v) { u32(floatToBits(v)); }
    void bytes(const std::uint8_t* data, std::size_t n) {
        if (reserve(n)) {
            if (n != 0) {
                std::memcpy(m_buf + m_pos, data, n);
            }
            m_pos += n;
        }
    }

    /// Bytes written so far.
    [[nodiscard]] std::size_t size() const { return m_pos; }
    /// False if any write did not fit.
    [[nodiscard]] bool ok() const { return !m_overflow; }
    /// size() if every write fitted, else 0 (the encoder convention).
    [[nodiscard]] std::size_t result() const { return m_overflow ? 0 : m_pos; }

private:
    bool reserve(std::size_t n) {
        if (m_overflow || n > m_cap - m_pos) {
            m_overflow = true;
            return false;
        }
        return true;
    }
    std::uint8_t* m_buf;
    std::size_t m_cap;
    std::size_t m_pos = 0;
    bool m_overflow = false;
};

/// Sequential little-endian reader over a byte range. Reading past the end returns 0 and sets the
/// underflow flag; check ok() once at the end.
class ByteReader {
public:
    ByteReader(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}

    [[nodiscard]] std::uint8_t u8() { return available(1) ? m_data[m_pos++] : 0; }
    [[nodiscard]] std::uint16_t u16() {
        if (!available(2)) {
            return 0;
        }
        const auto v = static_cast<std::uint16_t>(m_data[m_pos] | (m_data[m_pos + 1] << 8));
        m_pos += 2;
        return v;
    }
    [[nodiscard]] std::uint32_t u32() {
        if (!available(4)) {
            return 0;
        }
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) {
            v |= static_cast<std::uint32_t>(m_data[m_pos++]) << (8 * i);
        }
        return v;
    }
    [[nodiscard]] std::uint64_t u64() {
        if (!available(8)) {
            return 0;
        }
        std::uint64_t v = 0;
        for (int i = 0; i < 8; ++i) {
            v |= static_cast<std::uint64_t>(m_data[m_pos++]) << (8 * i);
        }
        return v;
    }
    [[nodiscard]] float f32() { return bitsToFloat(u32()); }
    void bytes(std::uint8_t* out, std::size_t n) {
        if (available(n)) {
            if (n != 0) {
                std::memcpy(out, m_data + m_pos, n);
            }
            m_pos += n;
        }
    }

    /// Bytes not yet read.
    [[nodiscard]] std::size_t remaining() const { return m_size - m_pos; }
    /// False if any read ran past the end.
    [[nodiscard]] bool ok() const { return !m_underflow; }

private:
    bool available(std::size_t n) {
        if (m_underflow || n > m_size - m_pos) {
            m_underflow = true;
            return false;
        }
        return true;
    }
    const std::uint8_t* m_data;
    std::size_t m_size;
    std::size_t m_pos = 0;
    bool m_underflow = false;
};

} // namespace rwp::protocol
