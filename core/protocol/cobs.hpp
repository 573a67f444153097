#pragma once
/// Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999), the framing of docs/protocol.md.
/// The encoded form contains no 0x00 byte; frames are terminated by a single 0x00 delimiter.
/// Blocks: a code byte c in 1..255 followed by c-1 non-zero data bytes; a block with c < 255
/// stands for its data followed by one 0x00, except the last block of a frame. An encoder never
/// writes an empty block after a final 255-block (254 non-zero bytes encode as FF + 254 bytes);
/// the decoders here also accept that optional trailing 0x01 block.

#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

inline constexpr std::uint8_t kFrameDelimiter = 0x00;

/// Worst-case COBS-encoded size of n bytes, without the delimiter.
[[nodiscard]] constexpr std::size_t cobsMaxEncodedSize(std::size_t n) { return n + n / 254 + 1; }

/// Incremental COBS encoder into a caller-supplied buffer (no scratch copy of the input).
class CobsWriter {
public:
    CobsWriter(std::uint8_t* out, std::size_t capacity);
    /// Appends one source byte.
    void put(std::uint8_t b);
    /// Appends source bytes.
    void put(const std::uint8_t* data, std::size_t n);
    /// Closes the last block and, if withDelimiter, appends the 0x00 delimiter.
    /// @return encoded length, or 0 if the output did not fit (nothing usable was produced)
    [[nodiscard]] std::size_t finish(bool withDelimiter);

private:
    void putByte(std::uint8_t b);
    std::uint8_t* m_out;
    std::size_t m_cap;
    std::size_t m_codePos = 0;
    std::size_t m_pos = 1;
    std::uint8_t m_code = 1;
    bool m_overflow = false;
};

/// COBS-encodes n bytes (no delimiter appended).
/// @return encoded length, or 0 if it does not fit into capacity
[[nodiscard]] std::size_t cobsEncode(const std::uint8_t* data, std::size_t n, std::uint8_t* out,
                                     std::size_t capacity);

/// Decodes one COBS block sequence (no delimiter inside; a trailing delimiter is not allowed).
/// @return decoded length, or 0 if the input is empty, malformed (a 0x00 byte, a block running
///         past the end) or the output does not fit. A valid encoding of zero bytes ("01")
///         also returns 0; frames are never empty, so this ambiguity is harmless.
[[nodiscard]] std::size_t cobsDecode(const std::uint8_t* data, std::size_t n, std::uint8_t* out,
                                     std::size_t capacity);

} // namespace rwp::protocol
