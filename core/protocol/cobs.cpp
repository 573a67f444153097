#include "core/protocol/cobs.hpp"

namespace rwp::protocol {

CobsWriter::CobsWriter(std::uint8_t* out, std::size_t capacity) : m_out(out), m_cap(capacity) {
    if (m_cap == 0) {
        m_overflow = true; // no room even for the first code byte
    }
}

void CobsWriter::putByte(std::uint8_t b) {
    if (m_pos >= m_cap) {
        m_overflow = true;
        return;
    }
    m_out[m_pos++] = b;
}

void CobsWriter::put(std::uint8_t b) {
    if (m_overflow) {
        return;
    }
    if (m_code == 0xFF) {
        // The current block is full (254 data bytes): close it without an implied zero and open
        // the next one lazily, so that a frame ending here gets no empty trailing block.
        m_out[m_codePos] = 0xFF;
        m_codePos = m_pos;
        putByte(0); // placeholder for the next code byte
        m_code = 1;
        if (m_overflow) {
            return;
        }
    }
    if (b == 0) {
        m_out[m_codePos] = m_code;
        m_codePos = m_pos;
        putByte(0);
        m_code = 1;
    } else {
        putByte(b);
        ++m_code;
    }
}

void CobsWriter::put(const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        put(data[i]);
    }
}

std::size_t CobsWriter::finish(bool withDelimiter) {
    if (m_overflow) {
        return 0;
    }
    m_out[m_codePos] = m_code;
    if (withDelimiter) {
        putByte(kFrameDelimiter);
    }
    return m_overflow ? 0 : m_pos;
}

std::size_t cobsEncode(const std::uint8_t* data, std::size_t n, std::uint8_t* out,
                       std::size_t capacity) {
    CobsWriter w(out, capacity);
    w.put(data, n);
    return w.finish(false);
}

std::size_t cobsDecode(const std::uint8_t* data, std::size_t n, std::uint8_t* out,
                       std::size_t capacity) {
    std::size_t in = 0;
    std::size_t len = 0;
    bool pendingZero = false;
    while (in < n) {
        const std::uint8_t code = data[in++];
        if (code == 0) {
            return 0;
        }
        if (pendingZero) {
            if (len >= capacity) {
                return 0;
            }
            out[len++] = 0;
        }
        const std::size_t blockLen = static_cast<std::size_t>(code) - 1;
        if (blockLen > n - in || blockLen > capacity - len) {
            return 0;
        }
        for (std::size_t k = 0; k < blockLen; ++k) {
            const std::uint8_t b = data[in++];
            if (b == 0) {
                return 0;
            }
            out[len++] = b;
        }
        pendingZero = code != 0xFF;
    }
    return len;
}

} // namespace rwp::protocol
