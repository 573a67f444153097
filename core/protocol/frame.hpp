#pragma once
/// Frame layer of docs/protocol.md:
///   wire  = COBS(body) 0x00
///   body  = [msg id u8][seq u16 LE][payload 0..N bytes][CRC-32 LE of id+seq+payload]
/// The id's payload length limits (messages.hpp) are checked before the CRC and before any
/// message decoder sees the payload; a body longer than the receive buffer is discarded while
/// it streams in and is never decoded. Every rejected frame is counted, and parsing resumes
/// after the next 0x00, so one corrupted byte costs at most the frame(s) it touches.

#include "core/protocol/cobs.hpp"
#include "core/protocol/crc32.hpp"
#include "core/protocol/messages.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

inline constexpr std::size_t kFrameHeaderSize = 3;  ///< id + seq
inline constexpr std::size_t kFrameCrcSize = 4;
inline constexpr std::size_t kFrameOverhead = kFrameHeaderSize + kFrameCrcSize;
/// Largest frame body (id + seq + largest payload + CRC) [bytes].
inline constexpr std::size_t kMaxFrameBody = kFrameOverhead + kMaxPayload;
/// Largest frame on the wire including its 0x00 delimiter [bytes]; size transmit slots with it.
inline constexpr std::size_t kMaxWireFrame = cobsMaxEncodedSize(kMaxFrameBody) + 1;

/// A validated frame. payload points into the decoder's buffer: valid only inside the callback
/// (or until the next pushByte()).
struct FrameView {
    MsgId id = MsgId::Invalid;
    std::uint16_t seq = 0;
    const std::uint8_t* payload = nullptr;
    std::size_t length = 0; ///< payload length [bytes]
};

/// Frames a payload into out: COBS body and trailing delimiter.
/// @return bytes written, or 0 if the id is unknown, len is outside the id's limits, or the
///         frame does not fit (in which case out holds nothing usable: never send a partial frame)
[[nodiscard]] std::size_t encodeFrame(MsgId id, std::uint16_t seq, const std::uint8_t* payload,
                                      std::size_t len, std::uint8_t* out, std::size_t capacity);

/// Receive-side counters. All wrap at 2^32.
struct DecoderStats {
    std::uint32_t bytes = 0;       ///< bytes fed, delimiters included
    std::uint32_t framesOk = 0;    ///< frames delivered to the callback
    std::uint32_t runts = 0;       ///< body shorter than id+seq+CRC (7 bytes)
    std::uint32_t cobsErrors = 0;  ///< delimiter inside a COBS block (truncated frame)
    std::uint32_t unknownId = 0;   ///< id not in the message table
    std::uint32_t badLength = 0;   ///< payload length outside the id's [min, max]
    std::uint32_t badCrc = 0;      ///< CRC mismatch
    std::uint32_t overflows = 0;   ///< body exceeded the receive buffer; discarded, not decoded

    /// All rejected frames.
    [[nodiscard]] std::uint32_t rejected() const {
        return runts + cobsErrors + unknownId + badLength + badCrc + overflows;
    }
};

/// Streaming frame decoder. Feed it any chunking of the byte stream; it calls back once per
/// validated frame. Allocation-free, O(1) state per byte, one Capacity-byte buffer.
/// Real-time use: pushByte() is safe from an interrupt (bounded work: the CRC of at most
/// Capacity bytes at a delimiter).
template <std::size_t Capacity = kMaxFrameBody>
class BasicFrameDecoder {
    static_assert(Capacity >= kFrameOverhead, "buffer must hold at least an empty frame");

public:
    /// Consumes one byte. @return true if it completed a valid frame, then readable by frame()
    [[nodiscard]] bool pushByte(std::uint8_t b) {
        ++m_stats.bytes;
        if (b == kFrameDelimiter) {
            return endFrame();
        }
        if (m_skipping) {
            return false;
        }
        if (m_blockRemaining == 0) { // b is a code byte
            if (m_started && m_pendingZero) {
                append(0);
            }
            m_started = true;
            m_blockRemaining = static_cast<std::uint8_t>(b - 1u);
            m_pendingZero = b != 0xFF;
        } else {
            append(b);
            --m_blockRemaining;
        }
        return false;
    }

    /// Consumes n bytes, calling onFrame(const FrameView&) for each valid frame.
    template <typename Callback>
    void feed(const std::uint8_t* data, std::size_t n, Callback&& onFrame) {
        for (std::size_t i = 0; i < n; ++i) {
            if (pushByte(data[i])) {
                onFrame(m_frame);
            }
        }
    }

    /// The frame completed by the last pushByte() that returned true.
    [[nodiscard]] const FrameView& frame() const { return m_frame; }
    [[nodiscard]] const DecoderStats& stats() const { return m_stats; }
    void resetStats() { m_stats = DecoderStats{}; }
    /// Drops any partial frame (e.g. after reopening the port); counters are kept.
    void reset() { restart(); }

private:
    void append(std::uint8_t b) {
        if (m_len >= Capacity) {
            ++m_stats.overflows;
            m_skipping = true; // discard until the next delimiter
            return;
        }
        m_buf[m_len++] = b;
    }

    void restart() {
        m_len = 0;
        m_blockRemaining = 0;
        m_pendingZero = false;
        m_started = false;
        m_skipping = false;
    }

    bool endFrame() {
        const bool skipping = m_skipping;
        const bool started = m_started;
        const bool truncated = m_blockRemaining != 0;
        const std::size_t len = m_len;
        restart();
        if (skipping || !started) {
            return false; // overflow already counted; empty frames (00 00) are ignored
        }
        if (truncated) {
            ++m_stats.cobsErrors;
            return false;
        }
        if (len < kFrameOverhead) {
            ++m_stats.runts;
            return false;
        }
        const MessageInfo* info = findMessage(m_buf[0]);
        if (info == nullptr) {
            ++m_stats.unknownId;
            return false;
        }
        const std::size_t payloadLen = len - kFrameOverhead;
        if (payloadLen < info->minPayload || payloadLen > info->maxPayload) {
            ++m_stats.badLength;
            return false;
        }
        const std::size_t crcPos = len - kFrameCrcSize;
        const std::uint32_t rxCrc = static_cast<std::uint32_t>(m_buf[crcPos]) |
                                    (static_cast<std::uint32_t>(m_buf[crcPos + 1]) << 8) |
                                    (static_cast<std::uint32_t>(m_buf[crcPos + 2]) << 16) |
                                    (static_cast<std::uint32_t>(m_buf[crcPos + 3]) << 24);
        if (crc32(m_buf.data(), crcPos) != rxCrc) {
            ++m_stats.badCrc;
            return false;
        }
        m_frame.id = info->id;
        m_frame.seq = static_cast<std::uint16_t>(m_buf[1] | (m_buf[2] << 8));
        m_frame.payload = m_buf.data() + kFrameHeaderSize;
        m_frame.length = payloadLen;
        ++m_stats.framesOk;
        return true;
    }

    std::array<std::uint8_t, Capacity> m_buf{};
    std::size_t m_len = 0;
    std::uint8_t m_blockRemaining = 0;
    bool m_pendingZero = false;
    bool m_started = false;
    bool m_skipping = false;
    FrameView m_frame{};
    DecoderStats m_stats{};
};

/// Decoder sized for every message of the protocol.
using FrameDecoder = BasicFrameDecoder<kMaxFrameBody>;

/// Frames lost between two consecutively received sequence numbers (u16, wrapping):
/// seqGap(5, 6) == 0, seqGap(65535, 0) == 0, seqGap(5, 9) == 3.
[[nodiscard]] constexpr std::uint16_t seqGap(std::uint16_t previous, std::uint16_t current) {
    return static_cast<std::uint16_t>(current - previous - 1u);
}

/// Per-direction transmit sequence counter. Take peek() for the frame being encoded and call
/// advance() only once the frame was actually queued, so a frame dropped for lack of transmit
/// buffer does not show up as a sequence gap at the receiver (it is counted in STATS instead).
class SeqCounter {
public:
    [[nodiscard]] std::uint16_t peek() const { return m_next; }
    void advance() { m_next = static_cast<std::uint16_t>(m_next + 1u); }

private:
    std::uint16_t m_next = 0;
};

/// Receive-side sequence tracking: counts frames lost (forward gaps) and stale frames
/// (duplicates or reordered, i.e. a jump backwards of less than half the range).
class SeqTracker {
public:
    /// Records a received seq. @return frames lost just before it (0 if none or stale)
    std::uint32_t update(std::uint16_t seq) {
        ++m_received;
        if (!m_haveLast) {
            m_haveLast = true;
            m_last = seq;
            return 0;
        }
        const std::uint16_t gap = seqGap(m_last, seq);
        if (gap >= 0x8000u) { // seq <= last: duplicate or reordered
            ++m_stale;
            return 0;
        }
        m_last = seq;
        m_lost += gap;
        return gap;
    }
    /// Forget the last seq (new connection); counters are kept.
    void resync() { m_haveLast = false; }
    [[nodiscard]] std::uint32_t lost() const { return m_lost; }
    [[nodiscard]] std::uint32_t stale() const { return m_stale; }
    [[nodiscard]] std::uint32_t received() const { return m_received; }

private:
    std::uint32_t m_lost = 0;
    std::uint32_t m_stale = 0;
    std::uint32_t m_received = 0;
    std::uint16_t m_last = 0;
    bool m_haveLast = false;
};

} // namespace rwp::protocol
